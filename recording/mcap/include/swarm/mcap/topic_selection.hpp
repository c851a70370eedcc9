// Which topics `swarm record` records: all of the topic table, the named ones, or those a
// regular expression matches. Throws swarm::Error naming an unknown topic or a bad regex.
#pragma once

#include <string>
#include <vector>

#include "swarm/dds/topics.hpp"

namespace swarm::mcap {

struct TopicSelection {
  bool all = false;
  std::vector<std::string> names;
  std::string regex;  // ECMAScript, matched against the whole topic name
};

std::vector<const dds::TopicInfo*> select_topics(const TopicSelection& s);

}  // namespace swarm::mcap
