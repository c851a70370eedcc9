// Where a vehicle carries its tag: the tag's centre and heading in the vehicle frame (x
// forward, y left, z up from the floor), and its size. The tag lies flat, face up, its top
// edge towards `yaw_deg` (0: the vehicle's forward). Tag coordinates are libapriltag's:
// (tx, ty) in [-1, 1]^2 across the black square, tx along the bitmap's columns, ty along its
// rows (ty = -1 is the top edge).
#pragma once

#include <opencv2/core.hpp>

namespace swarm::perception {

struct TagMount {
  double size_m = 0.3;  // the black square's edge
  double x_m = 0;
  double y_m = 0;
  double z_m = 0.25;    // height of the tag's face above the floor
  double yaw_deg = 0;
};

// The arena point (z up) of tag coordinate (tx, ty) on a vehicle at (x, y, yaw).
cv::Vec3d tag_point_in_arena(const TagMount& m, double vehicle_x_m, double vehicle_y_m, double vehicle_yaw_rad,
                             double tx, double ty);

}  // namespace swarm::perception
