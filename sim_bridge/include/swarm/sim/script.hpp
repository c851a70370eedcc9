// Scripted vehicles for quick checks and tests (not the agents: those are in agent/).
// `wander_*` depend only on (vehicle id, tick, seed), so a separate process can compute
// exactly the commands the in-process run used: this is what lockstep tests compare.
// `chase` looks at the world (in-process only): head for the nearest enemy, fire when legal.
#pragma once

#include <optional>
#include <vector>

#include "swarm/sim/world.hpp"

namespace swarm::sim {

Command wander_command(const Scenario& s, std::uint16_t id, std::uint32_t tick, std::uint64_t seed);
std::optional<std::uint16_t> wander_fire(const Scenario& s, std::uint16_t id, std::uint32_t tick, std::uint64_t seed);

void chase(const Scenario& s, const WorldState& w, std::vector<Command>& commands, std::vector<FireRequest>& fires);

}  // namespace swarm::sim
