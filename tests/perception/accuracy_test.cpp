// Localisation accuracy on synthetic frames with known poses: the default overhead camera
// (deploy/perception/sim-overhead.yaml), ten vehicles a frame on a jittered grid over the
// whole arena, headings all round. Prints the error distribution; then heavy blur (graceful
// loss: fewer detections, never a wrong pose) and a frame of the wrong size. Then the onboard
// camera (deploy/perception/sim-onboard.yaml) at random poses, localising from the wall tags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "swarm/core/error.hpp"
#include "swarm/perception/localiser.hpp"
#include "swarm/perception/scenario_landmarks.hpp"
#include "swarm/perception/synthetic_camera.hpp"
#include "swarm/sim/scenario.hpp"

namespace sp = swarm::perception;
namespace sc = swarm::perception;

namespace {

const std::string kConfig = SWARM_SOURCE_DIR "/deploy/perception/sim-overhead.yaml";

struct Errors {
  std::vector<double> pos_m, yaw_deg;
  int expected = 0, found = 0, wrong_id = 0;
  double rate() const { return expected ? static_cast<double>(found) / expected : 0; }
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())))];
}

// `frames` frames of ten vehicles over the arena (22 x 15 m, 0.6 m from the walls).
Errors run(const sp::PerceptionConfig& config, const sc::ImagingOptions& imaging, int frames, std::uint32_t seed) {
  sc::SyntheticCamera cam(config.camera, config.tag, imaging);
  sp::Localiser loc(config);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  Errors e;
  for (int f = 0; f < frames; ++f) {
    std::vector<sc::TagInView> truth;
    for (int k = 0; k < 10; ++k) {  // a 5 x 2 grid of cells, one vehicle anywhere in each
      const double cw = (22 - 1.2) / 5, ch = (15 - 1.2) / 2;
      truth.push_back({k + 1, 0.6 + cw * (k % 5) + 0.3 + (cw - 0.6) * u01(rng), 0.6 + ch * (k / 5) + 0.3 + (ch - 0.6) * u01(rng),
                       (u01(rng) * 2 - 1) * CV_PI});
    }
    cv::Mat frame = cam.render(truth);
    if (f == 0 && std::getenv("SWARM_DUMP_FRAME")) cv::imwrite(std::getenv("SWARM_DUMP_FRAME"), frame);  // to look at one
    auto r = loc.process(frame);
    EXPECT_TRUE(r.error.empty()) << r.error;
    e.expected += static_cast<int>(truth.size());
    for (const auto& fix : r.vehicles) {
      auto it = std::find_if(truth.begin(), truth.end(), [&](const auto& t) { return t.tag_id == fix.vehicle_id; });
      if (it == truth.end()) {
        ++e.wrong_id;
        continue;
      }
      ++e.found;
      e.pos_m.push_back(std::hypot(fix.estimate.x_m - it->x_m, fix.estimate.y_m - it->y_m));
      e.yaw_deg.push_back(std::abs(std::remainder(fix.estimate.yaw_rad - it->yaw_rad, 2 * CV_PI)) * 180 / CV_PI);
    }
  }
  return e;
}

void print(const char* what, const Errors& e) {
  std::printf("%s: detected %d of %d (%.2f%%), %d unknown ids\n", what, e.found, e.expected, 100 * e.rate(), e.wrong_id);
  std::printf("  position error (cm): median %.2f  p90 %.2f  p99 %.2f  max %.2f\n", 100 * quantile(e.pos_m, 0.5),
              100 * quantile(e.pos_m, 0.9), 100 * quantile(e.pos_m, 0.99), 100 * quantile(e.pos_m, 1));
  std::printf("  yaw error (deg):     median %.3f  p90 %.3f  p99 %.3f  max %.3f\n", quantile(e.yaw_deg, 0.5),
              quantile(e.yaw_deg, 0.9), quantile(e.yaw_deg, 0.99), quantile(e.yaw_deg, 1));
}

}  // namespace

TEST(Accuracy, DefaultCameraOverTheArena) {
  auto config = sp::load_perception_config(kConfig);
  auto e = run(config, {}, 100, 1);
  print("default camera, plane", e);
  EXPECT_GE(e.rate(), 0.99);
  EXPECT_EQ(e.wrong_id, 0);
  EXPECT_LT(quantile(e.pos_m, 1), 0.02);
  EXPECT_LT(quantile(e.yaw_deg, 1), 1.0);
}

TEST(Accuracy, PnpMethodAgrees) {
  auto config = sp::load_perception_config(kConfig);
  config.method = sp::PoseMethod::pnp;
  auto e = run(config, {}, 20, 2);
  print("default camera, pnp", e);
  // From 21 m a 17-pixel tag pins its depth badly: the 6-DoF pose is decimetres off, which
  // is why the plane method (known tag height) is the default. A sanity bound only.
  EXPECT_GE(e.rate(), 0.99);
  EXPECT_LT(quantile(e.pos_m, 0.5), 0.20);
}

TEST(Accuracy, NoiseAndExposure) {
  auto config = sp::load_perception_config(kConfig);
  sc::ImagingOptions im;
  im.noise_sigma = 4;
  im.exposure = 0.6;
  im.blur_sigma_px = 0.5;
  auto e = run(config, im, 20, 3);
  print("noise 4, exposure 0.6, blur 0.5 px", e);
  EXPECT_GE(e.rate(), 0.95);
  EXPECT_LT(quantile(e.pos_m, 1), 0.03);
}

TEST(Accuracy, HeavyBlurLosesDetectionsNotPoses) {
  auto config = sp::load_perception_config(kConfig);
  std::printf("blur sigma (px) -> detection rate, worst position error (cm)\n");
  double last_rate = 1;
  for (double sigma : {0.5, 1.0, 2.0, 3.0, 5.0}) {
    sc::ImagingOptions im;
    im.blur_sigma_px = sigma;
    auto e = run(config, im, 10, 4);
    std::printf("  %.1f -> %.1f%%, %.2f\n", sigma, 100 * e.rate(), e.pos_m.empty() ? 0.0 : 100 * quantile(e.pos_m, 1));
    EXPECT_EQ(e.wrong_id, 0) << "sigma " << sigma;
    if (!e.pos_m.empty()) {
      EXPECT_LT(quantile(e.pos_m, 1), 0.10) << "sigma " << sigma;  // what is found is still right
    }
    EXPECT_LE(e.rate(), last_rate + 0.05);
    last_rate = e.rate();
  }
  EXPECT_LT(last_rate, 0.5);  // heavy blur does lose the tags: the test can see a loss
}

// The onboard camera (deploy/perception/sim-onboard.yaml) on one vehicle at `frames` random
// poses in deploy/scenarios/onboard-3v3.yaml (off the obstacles, headings all round), seeing
// the scenario's wall tags; `found` counts the frames that gave a pose.
Errors run_onboard(const sc::ImagingOptions& imaging, int frames, std::uint32_t seed) {
  auto config = sp::load_perception_config(SWARM_SOURCE_DIR "/deploy/perception/sim-onboard.yaml");
  auto scenario = swarm::sim::load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/onboard-3v3.yaml");
  sc::ImagingOptions im = imaging;
  im.floor = false;
  sc::SyntheticCamera cam(config.camera, config.tag, im, sp::obstacle_outlines(scenario));
  const auto landmarks = sp::landmarks_of(scenario);
  sp::Localiser loc(config, landmarks, 1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  Errors e;
  for (int f = 0; f < frames; ++f) {
    swarm::sim::Vec2 p;
    do p = {0.5 + 21 * u01(rng), 0.5 + 14 * u01(rng)};
    while (std::any_of(scenario.obstacles.begin(), scenario.obstacles.end(), [&](const auto& o) { return o.overlaps_disc(p, 0.4); }));
    const double yaw = (u01(rng) * 2 - 1) * CV_PI;
    cam.set_pose(sp::camera_on_vehicle(config.mount, p.x, p.y, yaw));
    cv::Mat frame = cam.render({}, landmarks);
    if (f == 0 && std::getenv("SWARM_DUMP_FRAME")) cv::imwrite(std::getenv("SWARM_DUMP_FRAME"), frame);
    auto r = loc.process(frame);
    EXPECT_TRUE(r.error.empty()) << r.error;
    ++e.expected;
    for (const auto& fix : r.vehicles) {
      if (fix.vehicle_id != 1) {
        ++e.wrong_id;
        continue;
      }
      ++e.found;
      e.pos_m.push_back(std::hypot(fix.estimate.x_m - p.x, fix.estimate.y_m - p.y));
      e.yaw_deg.push_back(std::abs(std::remainder(fix.estimate.yaw_rad - yaw, 2 * CV_PI)) * 180 / CV_PI);
    }
  }
  return e;
}

TEST(Accuracy, OnboardCameraFromWallTags) {
  auto e = run_onboard({}, 200, 5);
  print("onboard camera, pnp on wall tags", e);
  // The frames without a pose face an obstacle or a corner with no tag in view, or see only
  // far tags that pin the pose too loosely (quality under pose.min_quality).
  EXPECT_GE(e.rate(), 0.85);
  EXPECT_EQ(e.wrong_id, 0);
  EXPECT_LT(quantile(e.pos_m, 0.5), 0.02);
  EXPECT_LT(quantile(e.pos_m, 0.9), 0.10);
  EXPECT_LT(quantile(e.pos_m, 1), 0.30);
  EXPECT_LT(quantile(e.yaw_deg, 0.9), 1.0);
}

TEST(Accuracy, OnboardCameraWithNoise) {
  sc::ImagingOptions im;
  im.noise_sigma = 2;
  auto e = run_onboard(im, 100, 6);
  print("onboard camera, noise 2", e);
  EXPECT_GE(e.rate(), 0.8);
  EXPECT_LT(quantile(e.pos_m, 0.5), 0.03);
  EXPECT_LT(quantile(e.pos_m, 1), 0.40);
}

TEST(Accuracy, OnboardNeedsWallTagsAndAVehicle) {
  auto config = sp::load_perception_config(SWARM_SOURCE_DIR "/deploy/perception/sim-onboard.yaml");
  EXPECT_TRUE(config.onboard);
  EXPECT_EQ(config.method, sp::PoseMethod::pnp);
  EXPECT_THROW(sp::Localiser{config}, swarm::Error);
  EXPECT_THROW(sp::Localiser(config, {}, 1), swarm::Error);
  EXPECT_THROW(sp::Localiser(config, {sp::Landmark{}}, 0), swarm::Error);
  auto fixed = sp::load_perception_config(kConfig);
  EXPECT_THROW(sp::Localiser(fixed, {sp::Landmark{}}, 1), swarm::Error);
  // a frame with no wall tag in it gives no pose, and no error
  sp::Localiser loc(config, {sp::Landmark{}}, 1);
  auto r = loc.process(cv::Mat(480, 640, CV_8UC1, cv::Scalar(150)));
  EXPECT_TRUE(r.error.empty());
  EXPECT_TRUE(r.vehicles.empty());
}

TEST(Accuracy, WrongFrameSizeIsRefusedWithAMessage) {
  auto config = sp::load_perception_config(kConfig);
  sp::Localiser loc(config);
  auto r = loc.process(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  EXPECT_NE(r.error.find("640x480"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("1280x720"), std::string::npos) << r.error;
  EXPECT_TRUE(r.vehicles.empty());
  auto ok = loc.process(cv::Mat(720, 1280, CV_8UC1, cv::Scalar(128)));  // and the next frame is fine
  EXPECT_TRUE(ok.error.empty());
  auto bad = loc.process(cv::Mat(720, 1280, CV_16UC1, cv::Scalar(128)));
  EXPECT_FALSE(bad.error.empty());
}

// For perception_cli_test.sh: with SWARM_FRAME_DIR set, writes five frames of the default
// camera (ten vehicles each) and, as the third file, one 640x480 image.
TEST(Accuracy, WritesAFolderOfFrames) {
  const char* dir = std::getenv("SWARM_FRAME_DIR");
  if (!dir) GTEST_SKIP() << "SWARM_FRAME_DIR not set";
  auto config = sp::load_perception_config(kConfig);
  sc::SyntheticCamera cam(config.camera, config.tag, {});
  std::vector<sc::TagInView> truth;
  for (int k = 0; k < 10; ++k) truth.push_back({k + 1, 2.0 + 2.0 * k, 4.0 + (k % 2) * 6, 0.3 * k});
  for (int i = 0; i < 6; ++i) {
    auto name = std::string(dir) + "/frame" + std::to_string(i) + ".png";
    ASSERT_TRUE(cv::imwrite(name, i == 2 ? cv::Mat(480, 640, CV_8UC1, cv::Scalar(100)) : cam.render(truth)));
  }
}
