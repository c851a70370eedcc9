#include "swarm/mcap/qos_text.hpp"

#include <fmt/format.h>

#include <charconv>
#include <vector>

namespace swarm::mcap {

namespace {

bool number(std::string_view s, double& v) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool starts(std::string_view s, std::string_view prefix, std::string_view& rest) {
  if (s.substr(0, prefix.size()) != prefix) return false;
  rest = s.substr(prefix.size());
  return true;
}

}  // namespace

std::optional<dds::Qos> parse_qos(std::string_view text, std::string* why) {
  std::vector<std::string_view> parts;
  for (std::size_t at = 0; at <= text.size();) {
    auto comma = text.find(", ", at);
    if (comma == std::string_view::npos) comma = text.size();
    parts.push_back(text.substr(at, comma - at));
    at = comma + 2;
  }
  auto fail = [&](std::string_view part) -> std::optional<dds::Qos> {
    if (why) *why = fmt::format("QoS '{}': cannot read '{}'", text, part);
    return std::nullopt;
  };
  if (parts.size() < 3) return fail(text);
  dds::Qos q;
  if (parts[0] == "reliable") q.reliability = dds::Qos::Reliability::reliable;
  else if (parts[0] == "best-effort") q.reliability = dds::Qos::Reliability::best_effort;
  else return fail(parts[0]);
  if (parts[1] == "transient-local") q.durability = dds::Qos::Durability::transient_local;
  else if (parts[1] == "volatile") q.durability = dds::Qos::Durability::volatile_;
  else return fail(parts[1]);
  std::string_view rest;
  double v = 0;
  if (parts[2] == "keep-all") q.depth = 0;
  else if (starts(parts[2], "keep-last ", rest) && number(rest, v) && v >= 1) q.depth = static_cast<int>(v);
  else return fail(parts[2]);
  for (std::size_t i = 3; i < parts.size(); ++i) {
    auto p = parts[i];
    if (p.size() > 2 && p.substr(p.size() - 2) == " s") p.remove_suffix(2);
    else return fail(parts[i]);
    if (starts(p, "deadline ", rest) && number(rest, v) && v > 0) q.deadline_s = v;
    else if (starts(p, "liveliness lease ", rest) && number(rest, v) && v > 0) q.liveliness_lease_s = v;
    else return fail(parts[i]);
  }
  return q;
}

}  // namespace swarm::mcap
