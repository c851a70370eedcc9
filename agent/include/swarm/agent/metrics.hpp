// Jitter and deadlock, measured per agent (PAPER-NOTES.md, last section), the same way for
// in-process and DDS runs: feed one sample per decision, read the figures at the end.
//   switches per minute of alive time;
//   oscillations: A -> B -> A with the return within `oscillation_window_s` of leaving A;
//   deadlock: the fraction of alive time spent, beyond `deadlock_grace_s`, in a state that
//     the stateless rules would leave (its exit conditions hold) but the agent does not;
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
  double stuck_since_ = -1;  // since when the rules have wanted to leave the current state
  // the last switch: from which state, and when
  std::optional<State> left_;
  double left_at_ = 0;
};

}  // namespace swarm::agent
