#include "swarm/agent/pose_fusion.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::agent {
namespace {

double age_s(const msg::VehiclePose& p, double now_s) { return now_s - static_cast<double>(p.stamp_ns) * 1e-9; }
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

const char* label(PoseChoice c) {
  switch (c) {
    case PoseChoice::mocap: return "mocap";
    case PoseChoice::camera: return "camera";
    case PoseChoice::none: break;
  }
  return "none";
}

void PoseFusion::reset() {
  choice_ = PoseChoice::none;
  last_.reset();
  switch_.reset();
  offset_x_ = offset_y_ = offset_yaw_ = 0;
}

std::optional<msg::VehiclePose> PoseFusion::update(const std::optional<msg::VehiclePose>& mocap,
                                                   const std::optional<msg::VehiclePose>& camera, double now_s) {
  switch_.reset();
  const bool mocap_ok = mocap && age_s(*mocap, now_s) <= config_.mocap_timeout_s;
  const bool camera_ok = camera && age_s(*camera, now_s) <= config_.camera_timeout_s && camera->quality >= config_.min_camera_quality;
  const PoseChoice want = mocap_ok ? PoseChoice::mocap : camera_ok ? PoseChoice::camera : PoseChoice::none;
  if (want == PoseChoice::none) return std::nullopt;  // keep the choice: a gap is not a switch
  const msg::VehiclePose& raw = want == PoseChoice::mocap ? *mocap : *camera;
  if (want != choice_) {
    if (choice_ != PoseChoice::none) {
      ++switches_;
      SourceSwitch s{choice_, want, now_s, 0, 0};
      if (last_) {
        // Start where the last output was; the offset is the disagreement, faded out below.
        offset_x_ = last_->motion.x_m - raw.motion.x_m;
        offset_y_ = last_->motion.y_m - raw.motion.y_m;
        offset_yaw_ = wrap(last_->yaw_rad - raw.yaw_rad);
        s.disagreement_m = std::hypot(offset_x_, offset_y_);
        s.disagreement_rad = std::abs(offset_yaw_);
      }
      switch_ = s;
      switched_at_s_ = now_s;
    }
    choice_ = want;
  }
  const double fade = config_.blend_s > 0 ? std::clamp(1 - (now_s - switched_at_s_) / config_.blend_s, 0.0, 1.0) : 0.0;
  msg::VehiclePose out = raw;
  out.motion.x_m = static_cast<float>(raw.motion.x_m + fade * offset_x_);
  out.motion.y_m = static_cast<float>(raw.motion.y_m + fade * offset_y_);
  out.yaw_rad = static_cast<float>(wrap(raw.yaw_rad + fade * offset_yaw_));
  if (fade == 0) offset_x_ = offset_y_ = offset_yaw_ = 0;
  last_ = out;
  return out;
}

}  // namespace swarm::agent
