// The scenario as the synthetic cameras and the onboard localiser see it: its wall tags as
// landmarks, its obstacles as outlines. One conversion for the bridge, `swarm perception` and
// the tests.
#pragma once

#include <vector>

#include "swarm/perception/tag_mount.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::perception {

std::vector<Landmark> landmarks_of(const sim::Scenario& s);
// Each obstacle's vertices (what SyntheticCamera draws on the floor and sees wall tags past).
std::vector<std::vector<cv::Point2d>> obstacle_outlines(const sim::Scenario& s);

}  // namespace swarm::perception
