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
#include <span>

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
  double sigma_m = 0;          // onboard: the position's expected error (corners found to 0.3 px)
};

// An onboard fix's quality is divided by 1 + (sigma_m / this)^2: a far, lone landmark pins
// the vehicle loosely, and says so.
inline constexpr double kSigmaScaleM = 0.1;

std::optional<VehicleEstimate> estimate_pose(const TagObservation& tag, const CameraModel& camera, const TagMount& mount,
                                             PoseMethod method);

// An onboard camera's vehicle from the landmarks among `tags` (the others are ignored): each
// landmark's square (IPPE, both of its solutions) proposes a camera pose, carried to the
// vehicle through `mount` (camera-to-vehicle) and put on the floor; each proposal's (x, y,
// yaw) is then fitted to every landmark corner seen (Levenberg-Marquardt on the reprojection)
// and the best fit wins. `camera`'s own pose is not used. tag_id is the largest landmark in
// the image, quality the weakest decode's margin times the fit over all corners and divided
// by 1 + (sigma_m / kSigmaScaleM)^2, and
// height_error_m the winning proposal's height above the floor before it was put there. nullopt
// when no landmark is among the tags.
std::optional<VehicleEstimate> estimate_from_landmarks(std::span<const TagObservation> tags,
                                                       std::span<const Landmark> landmarks, const Intrinsics& camera,
                                                       const CameraPose& mount);

}  // namespace swarm::perception
