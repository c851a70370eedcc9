// A real match drawn: swarm-bridge (real time x10) with swarm-scripted, recorded by
// swarm-record for ~3 s over Cyclone DDS on loopback (domain 201), then swarm-render to PNG
// frames. Every child is bounded in time and stopped by its pid.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>

#include "child_process.hpp"
#include "support/eventually.hpp"
#include "render_test_files.hpp"
#include "swarm/render/frame.hpp"
#include "swarm/render/replay.hpp"

namespace swarm::render {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr const char* kDomain = "201";  // this project's render tests use 200..209

int count(const cv::Mat& img, const cv::Scalar& c) {
  const cv::Vec3b want(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2]));
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == want;
  return n;
}

TEST(RenderIntegration, RecordedMatchBecomesFramesShowingTheVehicles) {
  test::TempDir d;
  const std::string scenario = std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper-3v3.yaml";
  const std::string rec = d.file("match.mcap");
  test::Child recorder({test::bin("swarm-record"), "-a", "-o", rec, "--backend", "cyclone", "--domain", kDomain,
                        "--duration", "3"},
                       d.file("record.txt"));
  test::Child scripted({test::bin("swarm-scripted"), "--backend", "cyclone", "--domain", kDomain, "--duration", "15",
                        "--scenario", scenario},
                       d.file("scripted.txt"));
  // The recorder's readers come up first: it says so once they are made.
  ASSERT_TRUE(swarm::test::eventually([&] { return recorder.output().find("record: ") != std::string::npos; }, 10s))
      << recorder.output();
  test::Child bridge({test::bin("swarm-bridge"), "--backend", "cyclone", "--domain", kDomain, "--seed", "4", "--speed",
                      "10", "--scenario", scenario, "--log-level", "warn"},
                     d.file("bridge.txt"));
  ASSERT_EQ(recorder.wait(30s), 0) << recorder.output();
  bridge.stop(5s);
  scripted.stop(5s);

  auto replay = load_replay(rec);
  EXPECT_EQ(replay.poses.size(), 6u) << recorder.output();
  EXPECT_FALSE(replay.statuses.empty());
  EXPECT_FALSE(replay.clocks.empty());

  const std::string frames = d.file("frames");
  auto r = test::run({test::bin("swarm-render"), rec, "-o", frames, "--scenario", scenario}, d.file("render.txt"));
  ASSERT_EQ(r.rc, 0) << r.output;
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(frames)) ++n;
  // About 3 s of recording at 10 fps (less the time before the bridge's first pose).
  EXPECT_GE(n, 15u) << r.output;
  EXPECT_LE(n, 40u) << r.output;
  ASSERT_TRUE(fs::exists(frames + "/frame_000000.png"));
  char last[32];
  std::snprintf(last, sizeof last, "/frame_%06zu.png", n - 1);
  ASSERT_TRUE(fs::exists(frames + last));

  auto first = cv::imread(frames + "/frame_000000.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(first.empty());
  FrameStyle style;
  EXPECT_EQ(first.size(), ArenaView(22, 15, style).frame_size());
  // Three discs per team, each ~ pi (0.2 m * 56.7 px/m)^2 ~ 400 pixels of exact team colour.
  EXPECT_GT(count(first, style.red), 3 * 250);
  EXPECT_GT(count(first, style.blue), 3 * 250);
  EXPECT_GT(count(first, style.obstacle), 10000);
}

}  // namespace
}  // namespace swarm::render
