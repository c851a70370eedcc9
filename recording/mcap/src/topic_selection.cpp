#include "swarm/mcap/topic_selection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <regex>

#include "swarm/core/error.hpp"

namespace swarm::mcap {

std::vector<const dds::TopicInfo*> select_topics(const TopicSelection& s) {
  int ways = (s.all ? 1 : 0) + (s.names.empty() ? 0 : 1) + (s.regex.empty() ? 0 : 1);
  if (ways == 0) throw Error("nothing to record: name topics, or give -a (all) or --regex");
  if (ways > 1) throw Error("give only one of: topic names, -a, --regex");
  std::vector<const dds::TopicInfo*> out;
  if (s.all) {
    for (const auto& t : dds::topics()) out.push_back(&t);
  } else if (!s.regex.empty()) {
    std::regex re;
    try {
      re = std::regex(s.regex, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      throw Error(fmt::format("--regex '{}': {}", s.regex, e.what()));
    }
    for (const auto& t : dds::topics())
      if (std::regex_match(std::string(t.name), re)) out.push_back(&t);
    if (out.empty()) throw Error(fmt::format("--regex '{}' matches no topic (swarm topics lists them)", s.regex));
  } else {
    for (const auto& n : s.names) {
      const auto* t = dds::find_topic(n);
      if (!t) throw Error(fmt::format("unknown topic '{}' (swarm topics lists them)", n));
      if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
    }
  }
  return out;
}

}  // namespace swarm::mcap
