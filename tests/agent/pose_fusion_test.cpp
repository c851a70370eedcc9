// Pose fusion: mocap while fresh, the camera after the staleness limit, mocap again when it
// returns; every switch counted; no step between outputs larger than the disagreement.
#include <gtest/gtest.h>

#include <cmath>

#include "swarm/agent/pose_fusion.hpp"

namespace ag = swarm::agent;
namespace msg = swarm::msg;

namespace {

msg::VehiclePose pose(double x, double y, double yaw, double t_s, msg::PoseSource src, float quality = 1) {
  msg::VehiclePose p;
  p.vehicle_id = 1;
  p.source = src;
  p.motion = {static_cast<float>(x), static_cast<float>(y), 0, 0};
  p.yaw_rad = static_cast<float>(yaw);
  p.quality = quality;
  p.stamp_ns = static_cast<std::int64_t>(std::llround(t_s * 1e9));
  return p;
}

}  // namespace

TEST(PoseFusion, NothingUsableIsNothing) {
  ag::PoseFusion f;
  EXPECT_FALSE(f.update(std::nullopt, std::nullopt, 1.0));
  auto old = pose(1, 1, 0, 0.0, msg::PoseSource::mocap);
  EXPECT_FALSE(f.update(old, std::nullopt, 1.0));  // 1 s old
  auto weak = pose(1, 1, 0, 1.0, msg::PoseSource::camera, 0.01f);
  EXPECT_FALSE(f.update(std::nullopt, weak, 1.0));  // below the quality floor
  EXPECT_EQ(f.switches(), 0);
}

TEST(PoseFusion, MocapDropoutAndBackWithoutJumps) {
  ag::PoseFusionConfig c;
  c.mocap_timeout_s = 0.3;
  c.blend_s = 0.5;
  ag::PoseFusion f(c);
  // The vehicle moves at 1 m/s along x; the camera sees it 5 cm off in y and 2 degrees off.
  const double dt = 0.1, cam_dy = 0.05, cam_dyaw = 2 * M_PI / 180;
  std::optional<msg::VehiclePose> mocap, prev;
  double worst_step = 0, worst_disagreement = 0;
  const double last_mocap_s = 1.9;  // the last sample before the dropout
  int on_camera = 0;
  for (int k = 0; k <= 60; ++k) {
    const double t = k * dt, x = t;
    const bool dropout = t >= 2.0 && t < 4.0;
    if (!dropout) mocap = pose(x, 0, 0, t, msg::PoseSource::mocap);
    auto camera = pose(x, cam_dy, cam_dyaw, t, msg::PoseSource::camera, 0.9f);
    auto out = f.update(mocap, camera, t);
    ASSERT_TRUE(out) << t;
    if (out->source == msg::PoseSource::camera) ++on_camera;
    if (prev) {
      double step = std::hypot(out->motion.x_m - prev->motion.x_m, out->motion.y_m - prev->motion.y_m);
      worst_step = std::max(worst_step, step);
    }
    if (t < last_mocap_s + c.mocap_timeout_s - 1e-9) {
      EXPECT_EQ(f.choice(), ag::PoseChoice::mocap) << t;
    }
    if (t > last_mocap_s + c.mocap_timeout_s + 1e-9 && t < 4.0) {
      EXPECT_EQ(f.choice(), ag::PoseChoice::camera) << t;
    }
    if (t >= 4.0) {
      EXPECT_EQ(f.choice(), ag::PoseChoice::mocap) << t;
    }
    // well after the switch to the camera, the output is the camera's pose
    if (t > 2.4 + c.blend_s + 1e-9 && t < 4.0) {
      EXPECT_NEAR(out->motion.y_m, cam_dy, 1e-6) << t;
      EXPECT_NEAR(out->yaw_rad, cam_dyaw, 1e-6) << t;
    }
    if (f.last_switch()) {
      const auto& s = *f.last_switch();
      EXPECT_GT(s.disagreement_m, 0);
      EXPECT_LT(s.disagreement_m, 0.5);
      worst_disagreement = std::max(worst_disagreement, s.disagreement_m);
    }
    if (t >= 4.0 + c.blend_s + 1e-9) {
      EXPECT_NEAR(out->motion.y_m, 0, 1e-6) << t;
    }
    prev = out;
  }
  EXPECT_EQ(f.switches(), 2);
  EXPECT_GT(on_camera, 10);
  // The last mocap pose is 0.4 m behind when the camera takes over (stale for 0.4 s): a plain
  // switch would step by that, plus the motion. The fade spreads it over blend_s.
  EXPECT_GT(worst_disagreement, 0.3);
  EXPECT_LE(worst_step, dt + worst_disagreement * dt / c.blend_s + 1e-5);
}

TEST(PoseFusion, StepNeverExceedsTheDisagreement) {
  ag::PoseFusion f;
  // A standing vehicle; the camera is 40 cm off. Plain switching would step 40 cm at once.
  auto mocap = pose(5, 5, 1, 0.0, msg::PoseSource::mocap);
  std::optional<msg::VehiclePose> prev;
  for (int k = 0; k < 20; ++k) {
    const double t = k * 0.1;
    if (k < 5) mocap = pose(5, 5, 1, t, msg::PoseSource::mocap);
    auto out = f.update(mocap, pose(5.4, 5, 1, t, msg::PoseSource::camera), t);
    ASSERT_TRUE(out);
    if (prev) {
      const double step = std::hypot(out->motion.x_m - prev->motion.x_m, out->motion.y_m - prev->motion.y_m);
      EXPECT_LE(step, 0.4 * 0.1 / f.config().blend_s + 1e-5) << t;
    }
    prev = out;
  }
  EXPECT_EQ(f.switches(), 1);
  ASSERT_TRUE(prev);
  EXPECT_NEAR(prev->motion.x_m, 5.4, 1e-5);  // and it ends on the camera's pose
}

TEST(PoseFusion, ResetForgetsTheLastPoseButKeepsTheCount) {
  ag::PoseFusion f;
  f.update(pose(1, 1, 0, 0, msg::PoseSource::mocap), std::nullopt, 0);
  f.update(std::nullopt, pose(1, 1, 0, 1, msg::PoseSource::camera), 1);
  EXPECT_EQ(f.switches(), 1);
  f.reset();
  auto out = f.update(pose(9, 9, 0, 2, msg::PoseSource::mocap), std::nullopt, 2);
  ASSERT_TRUE(out);
  EXPECT_FLOAT_EQ(out->motion.x_m, 9);  // no offset carried over from the last match
  EXPECT_EQ(f.switches(), 1);
}
