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

// A tag fixed in the arena (on a wall or an obstacle's face), the landmarks an onboard camera
// localises its vehicle from: upright, its face towards `facing_rad` (counter-clockwise from
// east), its top edge up, its centre at (x, y, z).
struct Landmark {
  int tag_id = 0;
  double x_m = 0, y_m = 0, z_m = 0.3;
  double facing_rad = 0;
  double size_m = 0.3;  // the black square's edge
};

// The arena point of tag coordinate (tx, ty) on a landmark: tx to the right as one faces
// the tag, ty down.
cv::Vec3d landmark_point(const Landmark& l, double tx, double ty);
// The landmark's frame in the arena: columns right (tx), up (-ty), out of the face.
cv::Matx33d landmark_rotation(const Landmark& l);

}  // namespace swarm::perception
