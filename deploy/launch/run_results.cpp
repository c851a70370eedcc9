#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/launch/results.hpp"
#include "swarm/msg/world.hpp"

namespace swarm::launch {
namespace {

using Json = nlohmann::ordered_json;  // keys in the order written (the schema's)
using Fields = std::map<std::string, std::string>;

constexpr const char* kFormat = "swarm-launch-results";
constexpr int kVersion = 1;

// A field of a tagged log line, converted; the error names the log, the line's
// tag and the key.
template <typename T>
T field(const Fields& f, const std::string& key, const std::string& where) {
  auto it = f.find(key);
  if (it == f.end()) throw Error(fmt::format("{}: no field '{}'", where, key));
  const std::string& s = it->second;
  T v{};
  if constexpr (std::is_same_v<T, std::string>) {
    return s;
  } else if constexpr (std::is_floating_point_v<T>) {
    // from_chars for double is in libstdc++ 11+; "nan" and "inf" parse and are
    // refused below
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v))
      throw Error(fmt::format("{}: field '{}': '{}' is not a finite number", where, key, s));
  } else {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size())
      throw Error(fmt::format("{}: field '{}': '{}' is not an integer in range", where, key, s));
  }
  return v;
}

std::string outcome_name(const std::string& label, const std::string& where) {
  if (label == "OUTCOME_RED_WIN") return "red_win";
  if (label == "OUTCOME_BLUE_WIN") return "blue_win";
  if (label == "OUTCOME_DRAW") return "draw";
  throw Error(fmt::format("{}: field 'outcome': unknown outcome '{}'", where, label));
}

std::string team_name(const std::string& label, const std::string& where) {
  if (label == "red" || label == "TEAM_RED") return "red";
  if (label == "blue" || label == "TEAM_BLUE") return "blue";
  throw Error(fmt::format("{}: field 'team': unknown team '{}'", where, label));
}

Json team_json(const TeamEntry& t) { return {{"decider", t.decider}, {"model", t.model}, {"policy", t.policy}}; }

// Reading JSON: each access names its path in the file.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  const Json& at(const Json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object()) throw fail(path, "not an object");
    auto it = j.find(key);
    if (it == j.end()) throw fail(join(path, key), "missing");
    return *it;
  }
  template <typename T>
  T get(const Json& j, const std::string& key, const std::string& path) const {
    const Json& v = at(j, key, path);
    const auto p = join(path, key);
    if constexpr (std::is_same_v<T, std::string>) {
      if (!v.is_string()) throw fail(p, "not a string");
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) throw fail(p, "not true or false");
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!v.is_number()) throw fail(p, "not a number");
    } else {
      if (!v.is_number_integer()) throw fail(p, "not an integer");
      if constexpr (std::is_unsigned_v<T>) {
        if (v.is_number_unsigned() ? v.get<std::uint64_t>() > std::numeric_limits<T>::max() : v.get<std::int64_t>() < 0)
          throw fail(p, "out of range");
      } else {
        if (!v.is_number_unsigned() && (v.get<std::int64_t>() < std::numeric_limits<T>::min() ||
                                        v.get<std::int64_t>() > std::numeric_limits<T>::max()))
          throw fail(p, "out of range");
        if (v.is_number_unsigned() &&
            v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
          throw fail(p, "out of range");
      }
    }
    return v.get<T>();
  }
  const Json& array(const Json& j, const std::string& key, const std::string& path) const {
    const Json& v = at(j, key, path);
    if (!v.is_array()) throw fail(join(path, key), "not a list");
    return v;
  }
  Error fail(const std::string& path, const std::string& what) const {
    return Error(fmt::format("{}: {}: {}", file_, path.empty() ? "(top)" : path, what));
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string file_;
};

TeamEntry read_team(const Reader& r, const Json& j, const std::string& path) {
  TeamEntry t;
  t.decider = r.get<std::string>(j, "decider", path);
  t.model = r.get<std::string>(j, "model", path);
  t.policy = r.get<std::string>(j, "policy", path);
  return t;
}

}  // namespace

RunResults gather_results(const Manifest& m, const std::string& bridge_log,
                          const std::vector<std::string>& agent_logs) {
  RunResults out;
  out.manifest = m;
  std::map<std::uint32_t, std::vector<AgentResult>> agents;
  for (const auto& log : agent_logs) {
    int n = 0;
    for (const auto& f : cli::read_tagged_lines(log, "figures")) {
      const auto where = fmt::format("{}: figures line {}", log, ++n);
      try {
        AgentResult a;
        a.id = field<int>(f, "id", where);
        a.team = team_name(field<std::string>(f, "team", where), where);
        a.decider = field<std::string>(f, "decider", where);
        a.alive_s = field<double>(f, "alive_s", where);
        a.switches_per_min = field<double>(f, "switches_per_min", where);
        a.oscillations = field<double>(f, "oscillations", where);
        a.deadlock = field<double>(f, "deadlock", where);
        a.stalled = field<double>(f, "stalled", where);
        a.rejected_p = field<std::uint64_t>(f, "rejected_p", where);
        a.overridden = f.count("overridden") ? field<double>(f, "overridden", where) : 0.0;
        agents[field<std::uint32_t>(f, "figures", where)].push_back(std::move(a));
      } catch (const Error& e) {
        out.skipped.emplace_back(e.what());
      }
    }
  }
  int n = 0;
  for (const auto& f : cli::read_tagged_lines(bridge_log, "match")) {
    const auto where = fmt::format("{}: match line {}", bridge_log, ++n);
    try {
      MatchResult r;
      r.match = field<std::uint32_t>(f, "match", where);
      r.seed = field<std::uint64_t>(f, "seed", where);
      if (field<std::string>(f, "outcome", where) == "OUTCOME_NONE") {  // stopped before its end
        out.unfinished.push_back(fmt::format(
            "match {} did not finish: stopped at tick {}, {} of its ticks on the lockstep timeout, median command "
            "{:.1f} ms "
            "after the clock",
            field<std::uint32_t>(f, "match", where), field<std::uint32_t>(f, "ticks", where),
            field<int>(f, "late_ticks", where), f.count("rtt_p50_ms") ? field<double>(f, "rtt_p50_ms", where) : 0.0));
        continue;
      }
      r.outcome = outcome_name(field<std::string>(f, "outcome", where), where);
      r.ticks = field<std::uint32_t>(f, "ticks", where);
      r.sim_s = field<double>(f, "sim_s", where);
      r.red_alive = field<int>(f, "red_alive", where);
      r.blue_alive = field<int>(f, "blue_alive", where);
      r.red_shots = field<int>(f, "red_shots", where);
      r.blue_shots = field<int>(f, "blue_shots", where);
      r.late_commands = field<int>(f, "late_commands", where);
      r.commands_due = field<int>(f, "commands_due", where);
      r.late_ticks = field<int>(f, "late_ticks", where);
      if (f.count("rtt_p50_ms")) r.rtt_p50_ms = field<double>(f, "rtt_p50_ms", where);
      if (auto it = agents.find(r.match); it != agents.end()) r.agents = it->second;
      out.matches.push_back(std::move(r));
    } catch (const Error& e) {
      out.skipped.emplace_back(e.what());
    }
  }
  // The bridge numbers this run's matches 1..matches: figures of any other match came from a
  // clock this run's bridge never wrote.
  for (const auto& [match, list] : agents)
    if (match < 1 || match > static_cast<std::uint32_t>(m.matches))
      for (const auto& a : list)
        out.foreign.push_back(
            fmt::format("agent {} reported figures of match {}, which this run's bridge (matches 1 to "
                        "{}) did not play: a clock of another run on the domain, or forged",
                        a.id, match, m.matches));
  return out;
}

std::vector<std::string> stalled_matches(const RunResults& r) {
  std::vector<std::string> out;
  for (const auto& m : r.matches)
    if (m.commands_due > 0 && 2 * static_cast<long>(m.late_commands) > m.commands_due)
      out.push_back(fmt::format("match {} stalled: {} of {} commands late ({:.0f}%); its result is not a normal one",
                                m.match, m.late_commands, m.commands_due, 100.0 * m.late_commands / m.commands_due));
    else if (m.ticks > 0 && 2 * static_cast<long>(m.late_ticks) > static_cast<long>(m.ticks))
      out.push_back(
          fmt::format("match {} stalled: {} of {} lockstep ticks ran on the timeout ({:.0f}%); its result is "
                      "not a normal one",
                      m.match, m.late_ticks, m.ticks, 100.0 * m.late_ticks / m.ticks));
    else if (m.rtt_p50_ms >= 1000 * msg::kLockstepWaitS)
      out.push_back(
          fmt::format("match {} stalled: its median command came {:.1f} ms after the clock (the agents wait "
                      "{:.0f} ms for a teammate's report or P before deciding without it); its result is not "
                      "a normal one",
                      m.match, m.rtt_p50_ms, 1000 * msg::kLockstepWaitS));
  return out;
}

std::string to_json(const RunResults& r) {
  const auto& m = r.manifest;
  Json matches = Json::array();
  for (const auto& x : r.matches) {
    Json agents = Json::array();
    for (const auto& a : x.agents)
      agents.push_back({{"id", a.id},
                        {"team", a.team},
                        {"decider", a.decider},
                        {"alive_s", a.alive_s},
                        {"switches_per_min", a.switches_per_min},
                        {"oscillations", a.oscillations},
                        {"deadlock", a.deadlock},
                        {"overridden", a.overridden},
                        {"stalled", a.stalled},
                        {"rejected_p", a.rejected_p}});
    matches.push_back({{"match", x.match},
                       {"seed", x.seed},
                       {"outcome", x.outcome},
                       {"ticks", x.ticks},
                       {"sim_s", x.sim_s},
                       {"red_alive", x.red_alive},
                       {"blue_alive", x.blue_alive},
                       {"red_shots", x.red_shots},
                       {"blue_shots", x.blue_shots},
                       {"late_commands", x.late_commands},
                       {"commands_due", x.commands_due},
                       {"late_ticks", x.late_ticks},
                       {"rtt_p50_ms", x.rtt_p50_ms},
                       {"agents", std::move(agents)}});
  }
  Json j = {{"format", kFormat},
            {"version", kVersion},
            {"manifest",
             {{"name", m.name},
              {"scenario", m.scenario},
              {"team_size", m.team_size},
              {"matches", m.matches},
              {"seed", m.seed},
              {"lockstep", m.lockstep},
              {"backend", m.backend},
              {"decision_period_s", m.decision_period_s},
              {"red", team_json(m.red)},
              {"blue", team_json(m.blue)}}},
            {"matches", std::move(matches)}};
  return j.dump(2) + "\n";
}

void write_results(const std::string& path, const RunResults& r) {
  namespace fs = std::filesystem;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw Error(fmt::format("--results {}: cannot write (does its folder exist?)", path));
    out << to_json(r);
    if (!out.flush()) throw Error(fmt::format("--results {}: write failed", path));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(fmt::format("--results {}: {}", path, ec.message()));
}

RunResults read_results(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot open", path));
  Json j = Json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw Error(fmt::format("{}: not JSON (truncated or damaged?)", path));
  Reader r(path);
  if (r.get<std::string>(j, "format", "") != kFormat) throw r.fail("format", fmt::format("not '{}'", kFormat));
  if (const int v = r.get<int>(j, "version", ""); v != kVersion)
    throw r.fail("version", fmt::format("{} (this build reads version {})", v, kVersion));
  RunResults out;
  const Json& m = r.at(j, "manifest", "");
  auto& mf = out.manifest;
  mf.name = r.get<std::string>(m, "name", "manifest");
  mf.scenario = r.get<std::string>(m, "scenario", "manifest");
  mf.team_size = r.get<int>(m, "team_size", "manifest");
  mf.matches = r.get<int>(m, "matches", "manifest");
  mf.seed = r.get<std::uint64_t>(m, "seed", "manifest");
  mf.lockstep = r.get<bool>(m, "lockstep", "manifest");
  mf.backend = r.get<std::string>(m, "backend", "manifest");
  mf.decision_period_s = r.get<double>(m, "decision_period_s", "manifest");
  mf.red = read_team(r, r.at(m, "red", "manifest"), "manifest.red");
  mf.blue = read_team(r, r.at(m, "blue", "manifest"), "manifest.blue");
  const Json& ms = r.array(j, "matches", "");
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const auto p = fmt::format("matches[{}]", i);
    const Json& x = ms[i];
    MatchResult mr;
    mr.match = r.get<std::uint32_t>(x, "match", p);
    mr.seed = r.get<std::uint64_t>(x, "seed", p);
    mr.outcome = r.get<std::string>(x, "outcome", p);
    if (mr.outcome != "red_win" && mr.outcome != "blue_win" && mr.outcome != "draw")
      throw r.fail(p + ".outcome", fmt::format("'{}' is not red_win, blue_win or draw", mr.outcome));
    mr.ticks = r.get<std::uint32_t>(x, "ticks", p);
    mr.sim_s = r.get<double>(x, "sim_s", p);
    mr.red_alive = r.get<int>(x, "red_alive", p);
    mr.blue_alive = r.get<int>(x, "blue_alive", p);
    mr.red_shots = r.get<int>(x, "red_shots", p);
    mr.blue_shots = r.get<int>(x, "blue_shots", p);
    mr.late_commands = r.get<int>(x, "late_commands", p);
    mr.commands_due = r.get<int>(x, "commands_due", p);
    if (x.contains("late_ticks")) mr.late_ticks = r.get<int>(x, "late_ticks", p);  // (not in the first files)
    if (x.contains("rtt_p50_ms")) mr.rtt_p50_ms = r.get<double>(x, "rtt_p50_ms", p);
    const Json& as = r.array(x, "agents", p);
    for (std::size_t k = 0; k < as.size(); ++k) {
      const auto q = fmt::format("{}.agents[{}]", p, k);
      const Json& y = as[k];
      AgentResult a;
      a.id = r.get<int>(y, "id", q);
      a.team = r.get<std::string>(y, "team", q);
      if (a.team != "red" && a.team != "blue")
        throw r.fail(q + ".team", fmt::format("'{}' is not red or blue", a.team));
      a.decider = r.get<std::string>(y, "decider", q);
      a.alive_s = r.get<double>(y, "alive_s", q);
      a.switches_per_min = r.get<double>(y, "switches_per_min", q);
      a.oscillations = r.get<double>(y, "oscillations", q);
      a.deadlock = r.get<double>(y, "deadlock", q);
      a.overridden = r.get<double>(y, "overridden", q);
      a.stalled = r.get<double>(y, "stalled", q);
      a.rejected_p = r.get<std::uint64_t>(y, "rejected_p", q);
      mr.agents.push_back(std::move(a));
    }
    out.matches.push_back(std::move(mr));
  }
  return out;
}

}  // namespace swarm::launch
