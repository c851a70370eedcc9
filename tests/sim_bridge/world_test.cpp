// The simulation core: physics limits, collisions, sensing, weapons, referee, determinism.
#include "swarm/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "swarm/sim/script.hpp"

namespace swarm::sim {
namespace {

Scenario open_field() {
  Scenario s;
  s.width_m = 100;
  s.height_m = 100;
  s.red = {1, {{45, 45}, {55, 55}}};
  s.blue = {1, {{80, 80}, {90, 90}}};
  s.max_steps = 100000;
  return s;
}

// Two vehicles placed by hand: shooter 1 (red) at `a` heading `yaw`, target 2 (blue) at `b`.
WorldState duel(const Scenario& s, Vec2 a, double yaw, Vec2 b) {
  WorldState w;
  w.vehicles.push_back({1, msg::Team::red, a, {}, yaw, true, s.missiles});
  w.vehicles.push_back({2, msg::Team::blue, b, {}, 0, true, s.missiles});
  return w;
}

TEST(Physics, SpeedAndAccelerationLimitsHold) {
  auto s = open_field();
  Rng rng(7);
  auto w = initial_world(s, rng);
  std::vector<msg::CombatEvent> events;
  for (int i = 0; i < 500; ++i) {
    std::vector<Command> c(2);
    for (auto& x : c) x = {rng.uniform(-20, 20), rng.uniform(-20, 20)};
    auto before = w.vehicles;
    step(s, w, c, {}, events);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_LE(norm(w.vehicles[k].v), s.max_speed_mps + 1e-9);
      EXPECT_LE(norm(w.vehicles[k].v - before[k].v), s.max_accel_mps2 * s.dt_s + 1e-9);
    }
  }
}

TEST(Physics, NothingEverEndsAStepInsideAnObstacleOrAnotherVehicle) {
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  s.red.count = s.blue.count = 10;
  s.hit_probability = 0;  // keep everyone alive and crowding
  s.max_steps = 100000;
  Rng rng(3);
  auto w = initial_world(s, rng);
  std::vector<msg::CombatEvent> events;
  for (int i = 0; i < 1000; ++i) {
    std::vector<Command> c;
    std::vector<FireRequest> f;
    chase(s, w, c, f);
    if (i % 3 == 0)
      for (auto& x : c) x = {rng.uniform(-3, 3), rng.uniform(-3, 3)};
    step(s, w, c, f, events);
    const double r = s.vehicle_radius_m;
    for (std::size_t a = 0; a < w.vehicles.size(); ++a) {
      auto p = w.vehicles[a].p;
      ASSERT_TRUE(p.x >= r && p.y >= r && p.x <= s.width_m - r && p.y <= s.height_m - r) << "step " << i;
      for (const auto& o : s.obstacles) ASSERT_FALSE(o.overlaps_disc(p, r - 1e-9)) << "vehicle " << a << " step " << i;
      for (std::size_t b = a + 1; b < w.vehicles.size(); ++b)
        ASSERT_GE(norm(p - w.vehicles[b].p), 2 * r - 1e-9) << a << " and " << b << " at step " << i;
    }
  }
}

TEST(Physics, NoTunnellingThroughAThinWallAtFullSpeed) {
  auto s = open_field();
  s.obstacles.push_back(Polygon::box({{60, 0}, {60.02, 100}}));  // 2 cm thick
  auto w = duel(s, {58, 50}, 0, {90, 90});
  Rng rng(1);
  std::vector<msg::CombatEvent> events;
  for (int i = 0; i < 100; ++i) {
    std::vector<Command> c{{100, 0}, {0, 0}};
    step(s, w, c, {}, events);
    ASSERT_LT(w.vehicles[0].p.x, 60.0) << "step " << i;
  }
  EXPECT_NEAR(w.vehicles[0].p.x, 60.0 - s.vehicle_radius_m, 0.1);
}

TEST(Weapons, SectorEdgeRangeAndSightDecideAShot) {
  auto s = open_field();
  const double half = s.attack_sector_deg / 2 * std::numbers::pi / 180;
  Vec2 a{50, 50};
  auto at = [&](double angle, double range) { return a + Vec2{std::cos(angle), std::sin(angle)} * range; };
  EXPECT_EQ(shot_rejection(s, duel(s, a, 0, at(0.2, 1.0)), 1, 2), "");
  EXPECT_EQ(shot_rejection(s, duel(s, a, 0, at(half - 1e-3, 1.0)), 1, 2), "");
  EXPECT_NE(shot_rejection(s, duel(s, a, 0, at(half, 1.0)), 1, 2).find("out of sector"), std::string::npos);
  EXPECT_NE(shot_rejection(s, duel(s, a, 0, at(-half, 1.0)), 1, 2).find("out of sector"), std::string::npos);
  EXPECT_EQ(shot_rejection(s, duel(s, a, 0, at(0, s.attack_radius_m - 1e-3)), 1, 2), "");
  EXPECT_NE(shot_rejection(s, duel(s, a, 0, at(0, s.attack_radius_m + 1e-3)), 1, 2).find("out of range"),
            std::string::npos);
  s.obstacles.push_back(Polygon::box({{50.5, 49}, {50.6, 51}}));
  EXPECT_EQ(shot_rejection(s, duel(s, a, 0, at(0, 1.0)), 1, 2), "no line of sight");
  auto w = duel(s, a, 0, at(0, 1.0));
  w.vehicles.push_back({3, msg::Team::red, {52, 52}, {}, 0, true, 2});
  EXPECT_EQ(shot_rejection(s, w, 1, 3), "target is a teammate");
  EXPECT_EQ(shot_rejection(s, w, 1, 9), "unknown target 9");
}

TEST(Weapons, MissilesRunOut) {
  auto s = open_field();
  s.hit_probability = 0;
  auto w = duel(s, {50, 50}, 0, {51, 50});
  Rng rng(1);
  std::vector<msg::CombatEvent> events;
  std::vector<Command> still(2);
  for (int i = 0; i < 3; ++i) {
    std::vector<FireRequest> f{{1, 2}};
    step(s, w, still, f, events);
  }
  ASSERT_EQ(w.vehicles[0].missiles, 0);
  int shots = 0, misses = 0;
  for (auto& e : events) {
    shots += e.kind == msg::CombatEventKind::shot;
    misses += e.kind == msg::CombatEventKind::miss;
  }
  EXPECT_EQ(shots, 2);
  EXPECT_EQ(misses, 2);
  EXPECT_EQ(events.back().kind, msg::CombatEventKind::shot_rejected);
  EXPECT_EQ(events.back().reason, "no missiles left");
}

TEST(Weapons, FlyingMissileHitsAfterItsFlight) {
  auto s = open_field();
  s.missile_speed_mps = 5;
  auto w = duel(s, {50, 50}, 0, {51.4, 50});
  Rng rng(1);
  std::vector<msg::CombatEvent> events;
  std::vector<Command> still(2);
  std::vector<FireRequest> f{{1, 2}};
  step(s, w, still, f, events);
  EXPECT_TRUE(w.vehicles[1].alive) << "1.4 m at 5 m/s takes more than one 0.1 s step";
  for (int i = 0; i < 5 && w.vehicles[1].alive; ++i) step(s, w, still, {}, events);
  EXPECT_FALSE(w.vehicles[1].alive);
  EXPECT_EQ(events.back().kind, msg::CombatEventKind::kill);
}

TEST(Referee, WinnerAndDrawAtTheTimeLimit) {
  auto s = open_field();
  auto w = duel(s, {50, 50}, 0, {51, 50});
  Rng rng(1);
  std::vector<msg::CombatEvent> events;
  std::vector<Command> still(2);
  std::vector<FireRequest> f{{1, 2}};
  step(s, w, still, f, events);
  EXPECT_EQ(w.outcome, msg::MatchOutcome::red_win);
  auto tick = w.tick;
  step(s, w, still, {}, events);
  EXPECT_EQ(w.tick, tick) << "a finished match does not step";

  s.max_steps = 10;
  auto d = duel(s, {50, 50}, 0, {60, 60});
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(d.finished());
    step(s, d, still, {}, events);
  }
  EXPECT_EQ(d.outcome, msg::MatchOutcome::draw);
}

TEST(Sensing, DetectionNeedsRangeAndSight) {
  auto s = open_field();
  auto w = duel(s, {50, 50}, 0, {51.9, 50});
  auto d = detect(s, w, 1);
  ASSERT_EQ(d.seen.size(), 1u);
  EXPECT_EQ(d.seen[0].vehicle_id, 2);
  EXPECT_NEAR(d.seen[0].range_m, 1.9, 1e-5);
  w.vehicles[1].p = {52.1, 50};
  EXPECT_TRUE(detect(s, w, 1).seen.empty()) << "beyond r_d";
  w.vehicles[1].p = {51, 50};
  s.obstacles.push_back(Polygon::box({{50.4, 49}, {50.6, 51}}));
  EXPECT_TRUE(detect(s, w, 1).seen.empty()) << "behind an obstacle";
}

// The hash of the whole trajectory of a wander match.
TEST(Sensing, GridDetectionEqualsTheDirectOne) {
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  s.red.count = s.blue.count = 30;
  s.hit_probability = 0;
  Rng rng(5);
  auto w = initial_world(s, rng);
  std::vector<msg::CombatEvent> events;
  for (int t = 0; t < 200; ++t) {
    std::vector<Command> c;
    std::vector<FireRequest> f;
    chase(s, w, c, f);
    step(s, w, c, f, events);
    auto all = detect_all(s, w);
    for (const auto& v : w.vehicles) ASSERT_EQ(all[v.id - 1u], detect(s, w, v.id)) << "vehicle " << v.id << " step " << t;
  }
}

std::uint64_t wander_run(std::uint64_t seed, int steps) {
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  s.max_steps = 100000;
  Rng rng(seed);
  auto w = initial_world(s, rng);
  std::vector<msg::CombatEvent> events;
  std::uint64_t trajectory = 0;  // every step's world, not only the last one
  for (int t = 0; t < steps && !w.finished(); ++t) {
    std::vector<Command> c;
    std::vector<FireRequest> f;
    for (const auto& v : w.vehicles) {
      c.push_back(wander_command(s, v.id, w.tick, seed));
      if (auto target = wander_fire(s, v.id, w.tick, seed)) f.push_back({v.id, *target});
    }
    step(s, w, c, f, events);
    trajectory = trajectory * 1099511628211ull ^ world_hash(w);
  }
  return trajectory;
}

// Several start regions per team (issue #21): vehicle k in region k mod n, with the region's
// heading; a region without one faces the other team's start.
TEST(Placement, VehiclesStartInTheirRegionsWithTheirHeadings) {
  auto s = load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/mixed-22x15.yaml");
  s.red.count = s.blue.count = 5;
  s.blue.start[1].heading_deg.reset();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    auto w = initial_world(s, MatchSeeds::of(seed));
    for (const auto* team : {&s.red, &s.blue}) {
      const std::size_t first = team == &s.red ? 0 : static_cast<std::size_t>(s.red.count);
      for (std::size_t k = 0; k < static_cast<std::size_t>(team->count); ++k) {
        const auto& v = w.vehicles[first + k];
        const auto& region = team->start[k % 2];
        SCOPED_TRACE(::testing::Message() << "seed " << seed << " vehicle " << v.id);
        EXPECT_TRUE(region.box.contains(v.p)) << v.p.x << ", " << v.p.y;
        if (region.heading_deg) {
          EXPECT_DOUBLE_EQ(v.yaw_rad, *region.heading_deg * std::numbers::pi / 180);
        } else {
          const Vec2 from = (region.box.min + region.box.max) * 0.5, to = s.red.start_centre();
          EXPECT_DOUBLE_EQ(v.yaw_rad, std::atan2(to.y - from.y, to.x - from.x));
        }
      }
    }
  }
}

TEST(Determinism, SameSeedSameWorldDifferentSeedDifferentWorld) {
  EXPECT_EQ(wander_run(42, 1000), wander_run(42, 1000));
  EXPECT_NE(wander_run(42, 1000), wander_run(43, 1000));
}

TEST(Determinism, TheHashIsPinnedAcrossBuilds) {
  // Recorded when the physics was written. A build (compiler, flags, library) that changes
  // it changes match results: look at why before updating this number.
  EXPECT_EQ(wander_run(42, 1000), GOLDEN_HASH);
}

}  // namespace
}  // namespace swarm::sim
