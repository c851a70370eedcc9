// Which pose a vehicle acts on: motion capture while it is fresh, the camera (AprilTag) pose
// once mocap is older than a staleness limit, and mocap again as soon as it returns. A
// switch never jumps: the new source starts offset to where the last output was, and the
// offset (at most the two sources' disagreement) fades out linearly over `blend_s`, so no
// step between two outputs is larger than that disagreement. Pure: the samples and the
// time are arguments. Not thread safe.
#pragma once

#include <optional>

#include "swarm/msg/sensing.hpp"

namespace swarm::agent {

struct PoseFusionConfig {
  double mocap_timeout_s = 0.3;     // mocap older than this is stale
  double camera_timeout_s = 0.5;    // so is a camera pose older than this
  double min_camera_quality = 0.05; // camera poses below are ignored
  double blend_s = 0.5;             // a switch's offset fades out over this long
};

enum class PoseChoice { none, mocap, camera };

struct SourceSwitch {
  PoseChoice from = PoseChoice::none, to = PoseChoice::none;
  double at_s = 0;
  double disagreement_m = 0;    // between the last output and the new source
  double disagreement_rad = 0;
};

class PoseFusion {
 public:
  explicit PoseFusion(PoseFusionConfig c = {}) : config_(c) {}
  // The pose to act on at `now_s` (sim time, the stamps' clock), from the latest sample of
  // each source; nullopt when neither is usable. Its `source` field says which one.
  std::optional<msg::VehiclePose> update(const std::optional<msg::VehiclePose>& mocap,
                                         const std::optional<msg::VehiclePose>& camera, double now_s);
  // Forgets the last output (a new match: the vehicles start elsewhere); keeps the count.
  void reset();
  PoseChoice choice() const { return choice_; }
  int switches() const { return switches_; }
  // The switch the last update() made, if it made one.
  const std::optional<SourceSwitch>& last_switch() const { return switch_; }
  const PoseFusionConfig& config() const { return config_; }

 private:
  PoseFusionConfig config_;
  PoseChoice choice_ = PoseChoice::none;
  int switches_ = 0;
  std::optional<SourceSwitch> switch_;
  std::optional<msg::VehiclePose> last_;
  double offset_x_ = 0, offset_y_ = 0, offset_yaw_ = 0, switched_at_s_ = 0;
};

const char* label(PoseChoice c);

}  // namespace swarm::agent
