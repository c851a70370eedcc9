// The state actions of the paper's table: what an agent does in each PFSM state, as a goal
// point for the motion planner, an optional shot and an optional team signal.
//   Search    sweep planning points covering the arena, one lane per teammate;
//   Track     close in on the chosen enemy to a stand-off point, fire when it is in the sector;
//   Escape    go to the reachable point that is farthest from the threats, out of their sight
//             behind an obstacle when one is near;
//   Cooperate ask the team for help against the threat, move toward the nearest teammate;
//   Support   answer a help request: go to the caller, engage its threat.
// Pure; `ActionMemory` is the little an agent remembers between decisions.
#pragma once

#include <optional>

#include "swarm/agent/conditions.hpp"
#include "swarm/agent/pfsm.hpp"

namespace swarm::agent {

struct ActionMemory {
  int sweep_point = 0;
};

struct Action {
  sim::Vec2 goal;
  std::optional<std::uint16_t> fire_at;      // a target inside the sector, to fire at now
  std::optional<HelpRequest> ask_for_help;   // Cooperate: the request to send
};

// `rank` and `team_size`: this agent's place among its team (0-based) for the sweep lanes.
Action act(const sim::Scenario& s, State state, const Perception& p, const Conditions& c, int rank, int team_size,
           ActionMemory& memory);

}  // namespace swarm::agent
