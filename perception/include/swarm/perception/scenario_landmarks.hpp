// The scenario's wall tags as the landmarks an onboard camera sees and localises from: one
// conversion for the bridge's synthetic cameras, `swarm perception` and the tests.
#pragma once

#include <vector>

#include "swarm/perception/tag_mount.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::perception {

std::vector<Landmark> landmarks_of(const sim::Scenario& s);

}  // namespace swarm::perception
