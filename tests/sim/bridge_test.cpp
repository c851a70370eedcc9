// The bridge node on the in-process transport (no sockets): braking on lost commands,
// mocap dropout, and several matches in a row with their own seeds.
#include "bridge.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "../support/dds_helpers.hpp"
#include "swarm/msg/command.hpp"
#include "swarm/msg/sensing.hpp"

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
  for (int i = 0; i < 15; ++i) {  // 0.3 s of wall time: 3 s of sim time
    msg::VelocityCommand c;
    c.vehicle_id = 1;
    c.vx_mps = 0.8f;
    w.write(c);
    std::this_thread::sleep_for(20ms);
  }
  float moving = 0;
  {
    std::lock_guard lock(m);
    ASSERT_FALSE(poses.empty());
    moving = speed(poses.back());
  }
  EXPECT_GT(moving, 0.7f);
  std::this_thread::sleep_for(1200ms);  // command timeout (0.5 s) plus braking (~0.5 s sim)
  std::lock_guard lock(m);
  EXPECT_LT(speed(poses.back()), 1e-3f) << "still moving after its commands stopped";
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

}  // namespace
}  // namespace swarm::sim
