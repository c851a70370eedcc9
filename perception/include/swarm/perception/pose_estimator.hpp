// A vehicle's pose in the arena from one tag observation: the camera model (intrinsics
// and camera-to-arena pose) and the tag's mount (tag-to-vehicle). Pure; allocates nothing.
//  - plane (default): the tag's corners back-projected onto its known height. Ground
//    vehicles carry the tag at a fixed height, so only x, y, yaw are free: the most
//    accurate choice for an overhead camera.
//  - pnp: a full 6-DoF pose (OpenCV's IPPE for squares), then projected to x, y, yaw; the
//    height error it finds is reported.
// Quality in [0, 1]: the decode's margin (up to 100) times the fit (1 at 0 px RMS
// reprojection error, 0.5 at 0.5 px), halved for a corrected bit error.
#pragma once

#include <optional>

#include "swarm/perception/camera_model.hpp"
#include "swarm/perception/tag_detector.hpp"
#include "swarm/perception/tag_mount.hpp"

namespace swarm::perception {

enum class PoseMethod { plane, pnp };

struct VehicleEstimate {
  int tag_id = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double quality = 0;
  double reprojection_px = 0;  // RMS over the four corners
  double height_error_m = 0;   // pnp: its tag height minus the mount's
  double side_px = 0;
};

std::optional<VehicleEstimate> estimate_pose(const TagObservation& tag, const CameraModel& camera, const TagMount& mount,
                                             PoseMethod method);

}  // namespace swarm::perception
