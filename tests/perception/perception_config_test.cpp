// The camera calibration (OpenCV format) and the perception config: the deployed files
// load; a missing or malformed file names the file and the field.
#include <gtest/gtest.h>

#include <fstream>

#include "swarm/core/error.hpp"
#include "swarm/perception/perception_config.hpp"
#include "support/temp_files.hpp"

namespace sp = swarm::perception;

namespace {

const std::string kDir = SWARM_SOURCE_DIR "/deploy/perception/";

std::string write(const swarm::test::TempDir& d, const std::string& name, const std::string& text) {
  std::ofstream(d.file(name)) << text;
  return d.file(name);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const swarm::Error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kCalibration = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
)";

}  // namespace

TEST(Calibration, TheDeployedFileLoads) {
  auto in = sp::load_calibration(kDir + "sim-overhead-calibration.yaml");
  EXPECT_EQ(in.width_px, 1280);
  EXPECT_EQ(in.height_px, 720);
  EXPECT_DOUBLE_EQ(in.k(0, 0), 1000);
  EXPECT_EQ(in.distortion.size(), 5u);
}

TEST(Calibration, ReadsDistortion) {
  swarm::test::TempDir d;
  auto in = sp::load_calibration(write(d, "c.yaml", kCalibration));
  EXPECT_EQ(in.width_px, 640);
  EXPECT_DOUBLE_EQ(in.distortion[0], -0.1);
}

TEST(Calibration, MissingFileIsNamed) {
  auto e = error_of([] { sp::load_calibration("/nonexistent/cam.yaml"); });
  EXPECT_NE(e.find("/nonexistent/cam.yaml"), std::string::npos) << e;
}

TEST(Calibration, MissingAndMalformedFieldsAreNamed) {
  swarm::test::TempDir d;
  std::string text = kCalibration;
  auto no_k = text.substr(0, text.find("camera_matrix")) + text.substr(text.find("distortion_coefficients"));
  auto e = error_of([&] { sp::load_calibration(write(d, "nok.yaml", no_k)); });
  EXPECT_NE(e.find("nok.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("camera_matrix"), std::string::npos) << e;

  auto no_w = text;
  no_w.replace(no_w.find("image_width: 640"), 16, "image_width: -3");
  e = error_of([&] { sp::load_calibration(write(d, "now.yaml", no_w)); });
  EXPECT_NE(e.find("image_width"), std::string::npos) << e;

  auto bad_k = text;
  bad_k.replace(bad_k.find("rows: 3"), 7, "rows: 2");
  bad_k.replace(bad_k.find("0., 0., 1. ]"), 12, "7. ]");
  e = error_of([&] { sp::load_calibration(write(d, "badk.yaml", bad_k)); });
  EXPECT_NE(e.find("camera_matrix"), std::string::npos) << e;

  e = error_of([&] { sp::load_calibration(write(d, "garbage.yaml", "%YAML:1.0\n---\nimage_width: [1, \n")); });
  EXPECT_NE(e.find("garbage.yaml"), std::string::npos) << e;
}

TEST(PerceptionConfig, TheDeployedFileLoads) {
  auto c = sp::load_perception_config(kDir + "sim-overhead.yaml");
  EXPECT_EQ(c.camera.intrinsics.width_px, 1280);
  EXPECT_DOUBLE_EQ(c.camera.pose.position_m[2], 21.5);
  EXPECT_DOUBLE_EQ(c.tag.size_m, 0.3);
  EXPECT_EQ(c.method, sp::PoseMethod::plane);
  // straight down: the optical axis is -z
  EXPECT_NEAR((c.camera.pose.rotation * cv::Vec3d(0, 0, 1))[2], -1, 1e-12);
}

TEST(PerceptionConfig, TheOnboardFileLoads) {
  auto c = sp::load_perception_config(kDir + "sim-onboard.yaml");
  EXPECT_TRUE(c.onboard);
  EXPECT_EQ(c.method, sp::PoseMethod::pnp);
  EXPECT_EQ(c.camera.intrinsics.width_px, 640);
  // looking forward: the optical axis is the vehicle's x, the image's down is -z
  EXPECT_NEAR((c.mount.rotation * cv::Vec3d(0, 0, 1))[0], 1, 1e-12);
  EXPECT_NEAR((c.mount.rotation * cv::Vec3d(0, 1, 0))[2], -1, 1e-12);
  // on a vehicle at (5, 4) facing north, the camera is 0.15 m north of it, looking north
  auto at = sp::camera_on_vehicle(c.mount, 5, 4, CV_PI / 2);
  EXPECT_NEAR(at.position_m[0], 5, 1e-12);
  EXPECT_NEAR(at.position_m[1], 4.15, 1e-12);
  EXPECT_NEAR(at.position_m[2], 0.3, 1e-12);
  EXPECT_NEAR((at.rotation * cv::Vec3d(0, 0, 1))[1], 1, 1e-12);
}

TEST(PerceptionConfig, OnboardErrorsAreNamed) {
  swarm::test::TempDir d;
  write(d, "cal.yaml", kCalibration);
  const std::string mount = "camera_to_vehicle: {position_m: [0.1, 0, 0.3], rpy_deg: [-90, 0, -90]}\n";
  const std::string fixed = "camera_to_arena: {position_m: [1, 2, 3], rpy_deg: [180, 0, 0]}\n";
  auto e = error_of([&] { sp::load_perception_config(write(d, "both.yaml", "calibration: cal.yaml\n" + mount + fixed)); });
  EXPECT_NE(e.find("both.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
  e = error_of([&] {
    sp::load_perception_config(write(d, "plane.yaml", "calibration: cal.yaml\n" + mount + "pose: {method: plane}\n"));
  });
  EXPECT_NE(e.find("plane.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("pose.method"), std::string::npos) << e;
  EXPECT_NE(e.find("pnp"), std::string::npos) << e;
  e = error_of([&] { sp::load_perception_config(write(d, "none.yaml", "calibration: cal.yaml\n")); });
  EXPECT_NE(e.find("camera_to_arena"), std::string::npos) << e;
}

// A calibration path too long for the system is a named error, not a filesystem exception
// (found by fuzzing).
TEST(PerceptionConfig, AnOverlongCalibrationPathIsANamedError) {
  swarm::test::TempDir d;
  const std::string name(300, 'c');
  auto e = error_of([&] {
    sp::load_perception_config(write(d, "long.yaml", "calibration: " + name + ".xml\ncamera_to_arena: {position_m: [1, 2, 3], "
                                                     "rpy_deg: [180, 0, 0]}\n"));
  });
  EXPECT_NE(e.find("long.yaml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open the file"), std::string::npos) << e;
}

TEST(PerceptionConfig, ErrorsNameFileLineAndField) {
  swarm::test::TempDir d;
  write(d, "cal.yaml", kCalibration);
  const std::string good = "calibration: cal.yaml\ncamera_to_arena: {position_m: [1, 2, 3], rpy_deg: [180, 0, 0]}\n";
  EXPECT_EQ(sp::load_perception_config(write(d, "good.yaml", good)).camera.intrinsics.width_px, 640);
  auto e = error_of([&] { sp::load_perception_config(write(d, "a.yaml", good + "detector: {threads: 0}\n")); });
  EXPECT_NE(e.find("a.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("detector.threads"), std::string::npos) << e;
  e = error_of([&] { sp::load_perception_config(write(d, "b.yaml", good + "tag: {size_mm: 3}\n")); });
  EXPECT_NE(e.find("tag.size_mm"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown"), std::string::npos) << e;
  e = error_of([&] { sp::load_perception_config(write(d, "c.yaml", "camera_to_arena: {position_m: [1, 2, 3], rpy_deg: [0, 0, 0]}\n")); });
  EXPECT_NE(e.find("'calibration': missing"), std::string::npos) << e;
  e = error_of([&] { sp::load_perception_config(write(d, "m.yaml", "calibration: nope.yaml\ncamera_to_arena: {position_m: [1, 2, 3], rpy_deg: [0, 0, 0]}\n")); });
  EXPECT_NE(e.find("m.yaml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("nope.yaml"), std::string::npos) << e;
  e = error_of([&] { sp::load_perception_config(write(d, "p.yaml", good + "pose: {method: magic}\n")); });
  EXPECT_NE(e.find("pose.method"), std::string::npos) << e;
  e = error_of([&] { sp::load_perception_config(write(d, "q.yaml", "calibration: cal.yaml\ncamera_to_arena: {position_m: [1, 2], rpy_deg: [0, 0, 0]}\n")); });
  EXPECT_NE(e.find("camera_to_arena.position_m"), std::string::npos) << e;
  e = error_of([&] { sp::load_perception_config(d.file("absent.yaml")); });
  EXPECT_NE(e.find("absent.yaml"), std::string::npos) << e;
}
