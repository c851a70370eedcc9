// The bridge node on the in-process transport (no sockets): braking on lost commands,
// mocap dropout (also in lockstep's re-sends), several matches in a row with their own
// seeds, and the synthetic camera's frames, localised where mocap says the vehicles are.
#include "swarm/sim/bridge.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <thread>

#include "support/dds_helpers.hpp"
#include "swarm/msg/camera.hpp"
#include "swarm/msg/command.hpp"
#include "swarm/msg/sensing.hpp"
#ifdef SWARM_HAVE_SYNTHETIC_CAMERA
#include "swarm/perception/frame_message.hpp"
#include "swarm/perception/localiser.hpp"
#endif

namespace swarm::sim {
namespace {

using namespace std::chrono_literals;

Scenario duel_scenario() {
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  s.red.count = s.blue.count = 1;
  s.max_steps = 1 << 20;
  return s;
}

struct Running {
  dds::Participant bridge_side, test_side;
  std::atomic<bool> stop{false};
  std::vector<MatchSummary> results;
  std::thread thread;
  Running(int domain, Scenario s, BridgeOptions o)
      : bridge_side(dds::Participant::create(test::options(dds::Backend::inproc, domain, "bridge"))),
        test_side(dds::Participant::create(test::options(dds::Backend::inproc, domain, "test"))) {
    thread = std::thread([this, s, o] {
      Bridge b(bridge_side, s, o);
      results = b.run(stop);
    });
  }
  // Waits for the bridge to finish its matches by itself.
  std::vector<MatchSummary> wait() {
    thread.join();
    return results;
  }
  ~Running() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
};

TEST(Bridge, AVehicleWhoseCommandsStopBrakesToAStop) {
  BridgeOptions o;
  o.speed = 10;  // ten sim seconds per wall second
  Running r(40, duel_scenario(), o);
  std::mutex m;
  std::vector<msg::VehiclePose> poses;
  auto reader = r.test_side.reader<msg::VehiclePose>(dds::topic::kMocapPose, {}, [&](const msg::VehiclePose& p, const dds::SampleInfo&) {
    std::lock_guard lock(m);
    if (p.vehicle_id == 1) poses.push_back(p);
  });
  auto w = r.test_side.writer<msg::VelocityCommand>(dds::topic::kVelocityCmd);
  auto speed = [](const msg::VehiclePose& p) { return std::hypot(p.motion.vx_mps, p.motion.vy_mps); };
  auto latest_speed = [&] {
    std::lock_guard lock(m);
    return poses.empty() ? -1.0f : speed(poses.back());
  };
  // Commands (one per poll, every few ms: well within the 0.5 s command timeout) until it moves.
  EXPECT_TRUE(test::eventually([&] {
    msg::VelocityCommand c;
    c.vehicle_id = 1;
    c.vx_mps = 0.8f;
    w.write(c);
    return latest_speed() > 0.7f;
  })) << "speed " << latest_speed();
  // No more commands: after the command timeout (0.5 s) it brakes (~0.5 s sim) to a stop.
  EXPECT_TRUE(test::eventually([&] { return latest_speed() >= 0 && latest_speed() < 1e-3f; }))
      << "still moving after its commands stopped: " << latest_speed() << " m/s";
}

TEST(Bridge, MocapDropoutLeavesAGapInThePoses) {
  auto s = duel_scenario();
  s.mocap_dropout_start_s = 1.0;
  s.mocap_dropout_duration_s = 1.0;
  BridgeOptions o;
  o.speed = 10;
  Running r(41, s, o);
  std::mutex m;
  std::vector<double> stamps;
  auto reader = r.test_side.reader<msg::VehiclePose>(dds::topic::kMocapPose, {}, [&](const msg::VehiclePose& p, const dds::SampleInfo&) {
    std::lock_guard lock(m);
    if (p.vehicle_id == 1) stamps.push_back(static_cast<double>(p.stamp_ns) * 1e-9);
  });
  EXPECT_TRUE(test::eventually([&] {
    std::lock_guard lock(m);
    return !stamps.empty() && stamps.back() > 2.5;
  }));
  std::lock_guard lock(m);
  int before = 0, during = 0, after = 0;
  for (double t : stamps) {
    if (t < 1.0) ++before;
    else if (t < 2.0 - 1e-9) ++during;
    else ++after;
  }
  EXPECT_GT(before, 3);
  EXPECT_EQ(during, 0);
  EXPECT_GT(after, 3);
}

TEST(Bridge, MatchesInARowEachWithItsSeed) {
  auto s = duel_scenario();
  s.max_steps = 20;
  BridgeOptions o;
  o.speed = 50;
  o.matches = 3;
  o.seed = 100;
  o.pause_between_s = 0.05;
  std::vector<MatchSummary> results;
  {
    Running r(42, s, o);
    auto status = r.test_side.reader<msg::MatchStatus>(dds::topic::kMatchStatus);
    std::set<std::pair<std::uint32_t, std::uint64_t>> finished;
    EXPECT_TRUE(test::eventually([&] {
      while (auto st = status.take())
        if (st->phase == msg::MatchPhase::finished) finished.insert({st->match_id, st->seed});
      return finished.size() == 3;
    }));
    EXPECT_EQ(finished, (std::set<std::pair<std::uint32_t, std::uint64_t>>{{1, 100}, {2, 101}, {3, 102}}));
    results = r.wait();
  }
  ASSERT_EQ(results.size(), 3u);
  for (const auto& m : results) {
    EXPECT_EQ(m.outcome, msg::MatchOutcome::draw);
    EXPECT_EQ(m.ticks, 20u);
  }
  EXPECT_NE(results[0].world_hash, results[1].world_hash);
}

TEST(Bridge, LockstepResendsKeepTheDropout) {
  auto s = duel_scenario();
  s.mocap_dropout_start_s = 0;
  s.mocap_dropout_duration_s = 0.5;
  s.lockstep_timeout_s = 0.25;  // nobody answers: each tick re-sends twice, then runs late
  BridgeOptions o;
  o.lockstep = true;
  o.start_timeout_s = 0.3;
  Running r(43, s, o);
  std::mutex m;
  std::vector<double> stamps;
  auto reader = r.test_side.reader<msg::VehiclePose>(dds::topic::kMocapPose, {}, [&](const msg::VehiclePose& p, const dds::SampleInfo&) {
    std::lock_guard lock(m);
    stamps.push_back(static_cast<double>(p.stamp_ns) * 1e-9);
  });
  EXPECT_TRUE(test::eventually([&] {
    std::lock_guard lock(m);
    return std::count_if(stamps.begin(), stamps.end(), [](double t) { return t > 0.55; }) >= 4;
  }, 10s));
  r.stop = true;
  r.wait();  // (before the reader goes)
  std::lock_guard lock(m);
  EXPECT_EQ(std::count_if(stamps.begin(), stamps.end(), [](double t) { return t < 0.5 - 1e-9; }), 0);
}

#ifdef SWARM_HAVE_SYNTHETIC_CAMERA
TEST(Bridge, SyntheticCameraFramesShowTheVehiclesWhereMocapSaysTheyAre) {
  auto s = duel_scenario();
  s.camera.enabled = true;
  s.camera.config = SWARM_SOURCE_DIR "/deploy/perception/sim-overhead.yaml";
  s.camera.rate_hz = 5;  // every other tick
  BridgeOptions o;
  o.speed = 5;
  Running r(44, s, o);
  std::mutex m;
  std::map<std::int64_t, std::map<int, msg::VehiclePose>> mocap;  // by stamp, by id
  std::vector<msg::CameraFrame> frames;
  auto poses = r.test_side.reader<msg::VehiclePose>(dds::topic::kMocapPose, {}, [&](const msg::VehiclePose& p, const dds::SampleInfo&) {
    std::lock_guard lock(m);
    mocap[p.stamp_ns][p.vehicle_id] = p;
  });
  auto camera = r.test_side.reader<msg::CameraFrame>(dds::topic::kCameraImage, {}, [&](const msg::CameraFrame& f, const dds::SampleInfo&) {
    std::lock_guard lock(m);
    frames.push_back(f);
  });
  auto w = r.test_side.writer<msg::VelocityCommand>(dds::topic::kVelocityCmd);
  EXPECT_TRUE(test::eventually([&] {
    for (std::uint16_t id : {1, 2}) {  // keep them moving
      msg::VelocityCommand c;
      c.vehicle_id = id;
      c.vx_mps = id == 1 ? 0.6f : -0.6f;
      c.vy_mps = 0.3f;
      w.write(c);
    }
    std::lock_guard lock(m);
    return frames.size() >= 6;
  }, 10s));
  r.stop = true;
  r.wait();  // no write may race the readers' destruction at the end of this scope
  auto config = perception::load_perception_config(s.camera.config);
  perception::Localiser loc(config);
  std::lock_guard lock(m);
  ASSERT_GE(frames.size(), 6u);
  int checked = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& f = frames[i];
    EXPECT_EQ(f.format, msg::PixelFormat::mono8);
    EXPECT_EQ(f.width_px, 1280);
    EXPECT_EQ(f.height_px, 720);
    if (i > 0) {
      EXPECT_EQ(f.stamp_ns - frames[i - 1].stamp_ns, 200'000'000);  // 5 Hz of sim time
    }
    auto v = perception::view_of(f);
    ASSERT_TRUE(v.error.empty()) << v.error;
    auto result = loc.process(v.image);
    ASSERT_TRUE(result.error.empty()) << result.error;
    EXPECT_EQ(result.vehicles.size(), 2u) << "frame " << i;
    auto truth = mocap.find(f.stamp_ns);
    if (truth == mocap.end()) continue;
    for (const auto& fix : result.vehicles) {
      auto t = truth->second.find(fix.vehicle_id);
      ASSERT_NE(t, truth->second.end());
      EXPECT_LT(std::hypot(fix.estimate.x_m - t->second.motion.x_m, fix.estimate.y_m - t->second.motion.y_m), 0.02);
      EXPECT_LT(std::abs(std::remainder(fix.estimate.yaw_rad - t->second.yaw_rad, 2 * M_PI)), M_PI / 180);
      ++checked;
    }
  }
  EXPECT_GE(checked, 8);
}
#endif  // SWARM_HAVE_SYNTHETIC_CAMERA

}  // namespace
}  // namespace swarm::sim
