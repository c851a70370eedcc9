// A whole match in process: the sim core and one AgentCore per vehicle, no DDS. This is the
// path the trainer and the experiments take; the DDS agent node runs the same AgentCore.
#pragma once

#include "swarm/agent/agent.hpp"

namespace swarm::agent {

struct MatchOptions {
  std::uint64_t seed = 1;
  AgentConfig red, blue;  // each team's decider and settings
  // If set, the wall time of every AgentCore::tick (decision, action and DWA), microseconds.
  std::vector<double>* tick_us = nullptr;
};

struct TeamResult {
  int alive = 0;
  int shots = 0;
  int kills = 0;
  BehaviourFigures mean;                  // per-agent figures averaged over the team
  std::array<double, kStates> occupancy{};  // fraction of alive time in each state
};

struct MatchResult {
  msg::MatchOutcome outcome = msg::MatchOutcome::none;
  std::uint32_t ticks = 0;
  std::uint64_t world_hash = 0;
  TeamResult red, blue;
};

MatchResult play_match(const sim::Scenario& s, const MatchOptions& o);

}  // namespace swarm::agent
