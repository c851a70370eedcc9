#include "swarm/agent/pfsm.hpp"

#include <cmath>

#include <fmt/format.h>

namespace swarm::agent {

std::string_view name(State s) {
  static constexpr std::array<std::string_view, kStates> names{"search", "track", "escape", "cooperate", "support"};
  return names[static_cast<std::size_t>(index(s))];
}

bool allowed(State from, State to) {
  // rows: from; columns: to (search, track, escape, cooperate, support)
  static constexpr bool mask[kStates][kStates] = {
      {true, true, true, false, true},   // search
      {true, true, true, true, false},   // track
      {true, true, true, true, false},   // escape
      {true, true, true, true, false},   // cooperate
      {true, true, true, false, true},   // support
  };
  return mask[index(from)][index(to)];
}

std::string check_matrix(const Matrix& p) {
  for (State from : kAllStates) {
    double sum = 0;
    for (State to : kAllStates) {
      float v = at(p, from, to);
      if (!std::isfinite(v)) return fmt::format("P({}, {}) is not finite", name(from), name(to));
      if (v < 0 || v > 1) return fmt::format("P({}, {}) = {} is outside [0, 1]", name(from), name(to), v);
      if (!allowed(from, to) && v > 1e-3f)
        return fmt::format("P({}, {}) = {} puts mass on a forbidden transition", name(from), name(to), v);
      sum += v;
    }
    if (std::abs(sum - 1.0) > 1e-3) return fmt::format("row {} sums to {}, not 1", name(from), sum);
  }
  return {};
}

State pfsm_step(const Matrix& p, State current) {
  State best = current;
  float best_p = at(p, current, current);
  for (State to : kAllStates) {
    if (!allowed(current, to)) continue;
    if (at(p, current, to) > best_p) {
      best = to;
      best_p = at(p, current, to);
    }
  }
  return best;
}

}  // namespace swarm::agent
