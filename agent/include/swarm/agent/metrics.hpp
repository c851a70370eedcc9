// Jitter and deadlock, measured per agent (PAPER-NOTES.md, last section), the same way for
// in-process and DDS runs: feed one sample per decision, read the figures at the end.
//   switches per minute of alive time;
//   oscillations: A -> B -> A with the return within `oscillation_window_s` of leaving A;
//   deadlock: the fraction of alive time spent, beyond `deadlock_grace_s`, not reacting: in a
//     state that the stateless rules would leave (the mask allowing it) for another successor
//     than the one they advised when the agent chose the state. Holding a state against the
//     same advice it was chosen against is a choice (an agent waiting in ambush); holding it
//     when the situation has changed the advice is a deadlock (a Track that never ends once
//     the enemy is gone, an ambush that does not spring when the enemy comes into view);
//   overridden: the fraction of alive time spent, beyond the grace, in a state the rules
//     would leave, whatever they advised at the choice (the deadlock figure before issue #14's
//     session 6; it counts waiting on purpose too);
//   stalled: the fraction of alive time with speed under 0.05 m/s while an enemy is in view.
#pragma once

#include <optional>

#include "swarm/agent/pfsm.hpp"

namespace swarm::agent {

struct BehaviourFigures {
  double alive_s = 0;
  int switches = 0;
  double switches_per_min = 0;
  int oscillations = 0;
  double deadlock_fraction = 0;
  double overridden_fraction = 0;
  double stalled_fraction = 0;
  std::array<double, kStates> time_in_state_s{};
};

class BehaviourMetrics {
 public:
  explicit BehaviourMetrics(double oscillation_window_s = 1.0, double deadlock_grace_s = 1.0)
      : window_s_(oscillation_window_s), grace_s_(deadlock_grace_s) {}
  // One decision: its time, the state after it, the speed, whether an enemy is in view and
  // the state the stateless rules would pick now.
  void add(double time_s, State state, double speed_mps, bool enemy_in_view, State rules_would_pick);
  BehaviourFigures figures() const;

 private:
  double window_s_, grace_s_;
  std::optional<double> last_t_;
  State state_ = State::search;
  BehaviourFigures f_;
  double stuck_since_ = -1;       // since when the rules have wanted to leave the current state
  double unresponsive_since_ = -1;  // since when they have advised another successor than at the choice
  std::optional<State> chosen_against_;  // the rules' advice when the current state was chosen
  // the last switch: from which state, and when
  std::optional<State> left_;
  double left_at_ = 0;
};

}  // namespace swarm::agent
