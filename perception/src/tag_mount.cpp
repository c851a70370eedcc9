#include "swarm/perception/tag_mount.hpp"

#include <cmath>

namespace swarm::perception {

cv::Vec3d tag_point_in_arena(const TagMount& m, double vx, double vy, double yaw, double tx, double ty) {
  // in the tag's own frame: forward is -ty (the top edge), left is -tx (seen from above)
  const double h = m.size_m / 2, fwd = -ty * h, left = -tx * h;
  const double ty_rad = m.yaw_deg * CV_PI / 180;
  // in the vehicle frame
  const double px = m.x_m + fwd * std::cos(ty_rad) - left * std::sin(ty_rad);
  const double py = m.y_m + fwd * std::sin(ty_rad) + left * std::cos(ty_rad);
  return {vx + px * std::cos(yaw) - py * std::sin(yaw), vy + px * std::sin(yaw) + py * std::cos(yaw), m.z_m};
}

cv::Matx33d landmark_rotation(const Landmark& l) {
  const double c = std::cos(l.facing_rad), s = std::sin(l.facing_rad);
  return {-s, 0, c,  //
          c, 0, s,   //
          0, 1, 0};
}

cv::Vec3d landmark_point(const Landmark& l, double tx, double ty) {
  const double h = l.size_m / 2;
  return cv::Vec3d(l.x_m, l.y_m, l.z_m) + landmark_rotation(l) * cv::Vec3d(tx * h, -ty * h, 0);
}

}  // namespace swarm::perception
