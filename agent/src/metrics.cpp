#include "swarm/agent/metrics.hpp"

namespace swarm::agent {

void BehaviourMetrics::add(double t, State state, double speed_mps, bool enemy_in_view, State rules_would_pick) {
  if (last_t_) {
    double dt = t - *last_t_;
    f_.alive_s += dt;
    f_.time_in_state_s[static_cast<std::size_t>(index(state_))] += dt;
    if (speed_mps < 0.05 && enemy_in_view) f_.stalled_fraction += dt;  // summed now, divided at the end
    auto beyond_grace = [&](double since) { return since >= 0 && t - since > grace_s_ ? std::min(dt, t - since - grace_s_) : 0.0; };
    f_.overridden_fraction += beyond_grace(stuck_since_);
    f_.deadlock_fraction += beyond_grace(unresponsive_since_);
  }
  if (last_t_ && state != state_) {
    ++f_.switches;
    if (left_ && *left_ == state && t - left_at_ <= window_s_) ++f_.oscillations;
    left_ = state_;
    left_at_ = t;
  }
  if (!last_t_ || state != state_) chosen_against_ = rules_would_pick;
  state_ = state;
  const bool leave = rules_would_pick != state && allowed(state, rules_would_pick);
  if (leave) {
    if (stuck_since_ < 0) stuck_since_ = t;
  } else {
    stuck_since_ = -1;
  }
  if (leave && rules_would_pick != chosen_against_) {
    if (unresponsive_since_ < 0) unresponsive_since_ = t;
  } else {
    unresponsive_since_ = -1;
  }
  last_t_ = t;
}

BehaviourFigures BehaviourMetrics::figures() const {
  BehaviourFigures f = f_;
  if (f.alive_s > 0) {
    f.switches_per_min = f.switches / (f.alive_s / 60.0);
    f.deadlock_fraction /= f.alive_s;
    f.overridden_fraction /= f.alive_s;
    f.stalled_fraction /= f.alive_s;
  }
  return f;
}

}  // namespace swarm::agent
