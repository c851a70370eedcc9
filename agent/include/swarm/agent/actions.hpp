// The state actions of the paper's table: what an agent does in each PFSM state, as a goal
// point for the motion planner, an optional shot and an optional team signal.
//   Search    head for an enemy a teammate sees, else for the cell of the team's search map
//             that has gone longest unseen;
//   Track     close in on the chosen enemy to a stand-off point, fire when it is in the sector;
//   Escape    go to the reachable point that is farthest from the threats, out of their sight
//             behind an obstacle when one is near;
//   Cooperate ask the team for help against the threat, move toward the nearest teammate;
//   Support   answer a help request: go to the caller, engage its threat.
// Pure; `ActionMemory` is the little an agent remembers between decisions.
#pragma once

#include <optional>
#include <vector>

#include "swarm/agent/conditions.hpp"
#include "swarm/agent/pfsm.hpp"

namespace swarm::agent {

// Where the enemy may be, as a team believes it: the arena in cells of about r_d, each with
// a weight. It starts on the enemy's start region; every step it spreads to the neighbouring
// cells at the vehicles' top speed, is cleared where a teammate (or the agent) looks, and is
// put where an enemy is seen. Every agent keeps its own copy from its own pose and sensors and
// its teammates' reports (poses and sightings), the same reports in process and over DDS, so
// the team shares it without a topic of its own. Search goes to the heaviest cell, discounted
// by the distance to it and by a teammate being nearer to it.
class SearchMap {
 public:
  static constexpr double kNearM = 6;        // a cell this far away is worth half as much
  static constexpr double kShared = 0.2;     // the worth of a cell a teammate is nearer to
  static constexpr double kKeep = 0.7;       // the target is kept while worth this share of the best

  // The team's looks and sightings of one step, in order: spread(), see() each pose, sighted()
  // each enemy seen.
  void spread(const sim::Scenario& s, const Perception& p, double time_s);
  void see(const sim::Scenario& s, sim::Vec2 where);
  void sighted(const sim::Scenario& s, sim::Vec2 where);
  sim::Vec2 goal(const sim::Scenario& s, const Perception& p);
  double weight(const sim::Scenario& s, sim::Vec2 q) const;  // of the cell holding q

 private:
  void layout(const sim::Scenario& s, msg::Team team);
  int cell(const sim::Scenario& s, sim::Vec2 q) const;
  sim::Vec2 centre(const sim::Scenario& s, int c) const;
  int nx_ = 0, ny_ = 0, target_ = -1;
  double now_ = 0, carried_s_ = 0;
  std::vector<double> mass_;
  std::vector<bool> open_;  // the centre is reachable (off the obstacles)
};

struct ActionMemory {
  SearchMap map;
};

struct Action {
  sim::Vec2 goal;
  std::optional<std::uint16_t> fire_at;      // a target inside the sector, to fire at now
  std::optional<HelpRequest> ask_for_help;   // Cooperate: the request to send
  std::optional<sim::Vec2> face;             // a point to turn toward (DwaInput::face)
};

// `memory.map` must have seen this tick's poses (AgentCore::tick does it).
Action act(const sim::Scenario& s, State state, const Perception& p, const Conditions& c, ActionMemory& memory);

}  // namespace swarm::agent
