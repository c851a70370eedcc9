// Real matches drawn. (1) swarm-bridge (real time x10) with swarm-scripted, recorded by
// swarm-record for ~3 s over Cyclone DDS on loopback (domain 201), then swarm-render to PNG
// frames: on sim time (the default) the ~30 s simulated, on log time the ~3 s recorded.
// (2) A lockstep match through `swarm launch --record` (domain 202), much faster than real
// time: its frames cover the match's simulated length (launch's --results). Every child is
// bounded in time and stopped by its pid.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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

std::size_t files_in(const std::string& folder) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(folder)) ++n;
  return n;
}

// The simulated span of a recording of one match, from its clocks: first to last tick, plus one.
double sim_span_s(const Replay& r) {
  return r.clocks.back().msg.sim_time_s - r.clocks.front().msg.sim_time_s + r.clocks.back().msg.dt_s;
}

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
  const std::size_t n = files_in(frames);
  // Sim time: ~3 s of recording at x10 is ~30 s simulated, a frame per 0.1 s of it (from the
  // first full round of poses, a tick or two after the first clock).
  const double span = sim_span_s(replay);
  EXPECT_GT(span, 15.0) << r.output;
  EXPECT_GE(static_cast<double>(n), span * 10 - 3) << r.output;
  EXPECT_LE(static_cast<double>(n), span * 10 + 1) << r.output;
  // Log time: about 3 s of recording at 10 fps (less the time before the bridge's first pose).
  auto l = test::run({test::bin("swarm-render"), rec, "-o", d.file("log"), "--time", "log", "--scenario", scenario},
                     d.file("render-log.txt"));
  ASSERT_EQ(l.rc, 0) << l.output;
  EXPECT_GE(files_in(d.file("log")), 15u) << l.output;
  EXPECT_LE(files_in(d.file("log")), 40u) << l.output;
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

TEST(RenderIntegration, ALockstepMatchRendersAtItsSimulatedLength) {
  test::TempDir d;
  const std::string run = d.file("run"), results = d.file("results.json");
  auto launch = test::run({test::bin("swarm-launch"), std::string(SWARM_SOURCE_DIR) + "/deploy/manifests/3v3.yaml",
                           "--scenario", std::string(SWARM_SOURCE_DIR) + "/deploy/scenarios/paper-3v3.yaml",
                           "--matches", "1", "--seed", "2", "--record", "--run-dir", run, "--results", results,
                           "--domain", "202", "--timeout", "120", "--log-level", "warn"},
                          d.file("launch.txt"), 150s);
  ASSERT_EQ(launch.rc, 0) << launch.output;
  std::ifstream in(results);
  const auto json = nlohmann::json::parse(in);
  ASSERT_EQ(json.at("matches").size(), 1u);
  const double sim_s = json.at("matches").at(0).at("sim_s").get<double>();
  const std::string rec = run + "/match.mcap";
  auto replay = load_replay(rec);
  ASSERT_FALSE(replay.clocks.empty());
  // The match's own time on the log, tick 1 to the last (the file also holds the start-up, and
  // tick 0 waits for every agent's first command).
  std::uint64_t tick1_ns = replay.clocks.back().log_time_ns;
  for (const auto& c : replay.clocks)
    if (c.msg.tick >= 1) {
      tick1_ns = c.log_time_ns;
      break;
    }
  const double recorded_s = static_cast<double>(replay.clocks.back().log_time_ns - tick1_ns) * 1e-9;
  EXPECT_LT(recorded_s, sim_s) << "lockstep ran slower than real time: nothing to show";

  auto r = test::run({test::bin("swarm-render"), rec, "-o", d.file("frames"), "--fps", "5", "--timeline",
                      d.file("timeline.png")},
                     d.file("render.txt"));
  ASSERT_EQ(r.rc, 0) << r.output;
  // 5 frames per simulated second of the match, from the first full round of poses.
  const auto n = static_cast<double>(files_in(d.file("frames")));
  EXPECT_GE(n, std::floor(sim_s * 5) - 2) << r.output << " (match " << sim_s << " s simulated, " << recorded_s
                                          << " s recorded)";
  EXPECT_LE(n, std::floor(sim_s * 5) + 2) << r.output;
  EXPECT_NE(r.output.find("of sim time"), std::string::npos) << r.output;
  EXPECT_FALSE(cv::imread(d.file("timeline.png"), cv::IMREAD_COLOR).empty());
}

}  // namespace
}  // namespace swarm::render
