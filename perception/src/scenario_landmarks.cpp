#include "swarm/perception/scenario_landmarks.hpp"

#include <cmath>

namespace swarm::perception {

std::vector<Landmark> landmarks_of(const sim::Scenario& s) {
  std::vector<Landmark> out;
  for (const auto& t : s.wall_tags) out.push_back({t.id, t.x_m, t.y_m, t.z_m, t.facing_deg * CV_PI / 180, t.size_m});
  return out;
}

std::vector<std::vector<cv::Point2d>> obstacle_outlines(const sim::Scenario& s) {
  std::vector<std::vector<cv::Point2d>> out;
  for (const auto& o : s.obstacles) {
    out.emplace_back();
    for (const auto& v : o.vertices()) out.back().emplace_back(v.x, v.y);
  }
  return out;
}

}  // namespace swarm::perception
