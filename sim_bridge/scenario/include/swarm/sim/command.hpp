// What a vehicle is told each step: a velocity set-point and, at most once, a shot. The
// world stepper takes them; the agent's decision core makes them (it sees this header and
// the scenario, not the stepper).
#pragma once

#include <cstdint>

namespace swarm::sim {

// A velocity set-point; the vehicle accelerates towards it within its limits.
struct Command {
  double vx_mps = 0, vy_mps = 0;
};

struct FireRequest {
  std::uint16_t shooter = 0, target = 0;
};

}  // namespace swarm::sim
