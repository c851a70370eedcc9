// Everything the perception node needs to know about one camera: its calibration file
// (OpenCV format), its pose in the arena, the tags the vehicles carry and the detector's
// settings. deploy/perception/sim-overhead.yaml is the synthetic camera's; the bridge
// renders from the same file, so the two always agree. Plain values.
#pragma once

#include <string>

#include "swarm/perception/camera_model.hpp"
#include "swarm/perception/pose_estimator.hpp"
#include "swarm/perception/tag_detector.hpp"
#include "swarm/perception/tag_mount.hpp"

namespace swarm::perception {

// A camera is fixed in the arena (`camera_to_arena`: it localises the vehicles' tags) or
// carried by a vehicle (`camera_to_vehicle`, `onboard`: it localises its own vehicle from the
// scenario's wall tags, with the pnp method).
struct PerceptionConfig {
  std::string calibration;  // as resolved: relative paths are against the config file's folder
  CameraModel camera;       // intrinsics from `calibration`, pose from camera_to_arena
  bool onboard = false;     // the file has camera_to_vehicle instead
  CameraPose mount;         // onboard: the camera-to-vehicle transform
  TagMount tag;
  int id_offset = 0;        // vehicle id = tag id + id_offset
  DetectorConfig detector;
  PoseMethod method = PoseMethod::plane;
  double min_quality = 0.05;  // estimates below are not published
};

// Reads the YAML file and the calibration it names. Throws swarm::Error with
// file:line:column and the field for a missing field, an unknown field or a bad value.
PerceptionConfig load_perception_config(const std::string& path);

}  // namespace swarm::perception
