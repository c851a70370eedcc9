#pragma once
#include <string>
namespace swarm::bench {
// Compares a recording with a recording of its replay: per channel (topic, partition) the
// same messages in the same order, and the timing error distribution of the replay. Prints
// the figures; returns 0 when the streams are the same, 1 otherwise.
int run_replay_compare(const std::string& recorded, const std::string& replayed);
}  // namespace swarm::bench
