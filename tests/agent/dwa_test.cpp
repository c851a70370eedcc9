// The DWA planner driving vehicles through the real sim core: obstacles, limits, a crossing
// neighbour, stopping at the goal, dead ends.
#include "swarm/agent/dwa.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <vector>

#include "swarm/msg/world.hpp"
#include "swarm/sim/rng.hpp"
#include "swarm/sim/world.hpp"

// Counts heap allocations, to check that dwa() makes none.
static long g_allocations = 0;
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace swarm::agent {
namespace {

using sim::Command;
using sim::Polygon;
using sim::Scenario;
using sim::Vec2;
using sim::WorldState;

constexpr double kInf = std::numeric_limits<double>::infinity();

Scenario paper() {
  auto s = sim::load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  s.max_steps = 1000000;
  return s;
}

Scenario open_field() {
  Scenario s;
  s.width_m = 20;
  s.height_m = 20;
  s.red = {1, {{1, 1}, {3, 3}}};
  s.blue = {1, {{17, 17}, {19, 19}}};
  s.max_steps = 1000000;
  return s;
}

// Vehicle 1 (red, driven by the planner) at p with velocity v; vehicle 2 (blue) parked far
// away (the referee ends a match with one team only).
WorldState world(const Scenario& s, Vec2 p, Vec2 v = {}, Vec2 other = {-1, -1}, Vec2 other_v = {}) {
  WorldState w;
  w.vehicles.push_back({1, msg::Team::red, p, v, 0, true, 0});
  if (other.x < 0) other = {s.width_m - 0.5, 0.5};
  w.vehicles.push_back({2, msg::Team::blue, other, other_v, 0, true, 0});
  return w;
}

double obstacle_clearance(const Scenario& s, Vec2 p) {
  double d = std::min({p.x, s.width_m - p.x, p.y, s.height_m - p.y});
  for (const auto& o : s.obstacles) d = std::min(d, o.contains(p) ? 0.0 : o.boundary_distance(p));
  return d - s.vehicle_radius_m;
}

struct Trace {
  int steps = 0;
  bool reached = false;         // within the stop radius and stopped
  double min_clearance_m = kInf;  // vehicle 1's surface to walls and obstacles
  double min_gap_m = kInf;        // vehicle 1's surface to vehicle 2's
  int clipped = 0;                // steps where the sim did not follow the command exactly
  int blocked = 0;
};

// Drives vehicle 1 towards `goal` with dwa(), vehicle 2 with the constant command `other`,
// until vehicle 1 has stopped at the goal or after max_steps. Checks on every step that
// the command lies in the dynamic window and that the sim's limits hold.
Trace drive(const Scenario& s, WorldState& w, Vec2 goal, int max_steps, bool see_neighbour = true,
          Command other = {}, const DwaParams& params = {}) {
  Trace run;
  sim::Rng rng(1);
  std::vector<msg::CombatEvent> events;
  const double dv_max = s.max_accel_mps2 * s.dt_s;
  for (; run.steps < max_steps; ++run.steps) {
    const auto& me = w.vehicles[0];
    Neighbour nb{w.vehicles[1].p, w.vehicles[1].v};
    DwaInput in{me.p, me.v, goal, 0.1, see_neighbour ? std::span<const Neighbour>(&nb, 1) : std::span<const Neighbour>()};
    if (sim::norm(goal - me.p) <= in.stop_radius_m && sim::norm(me.v) < 1e-12) {
      run.reached = true;
      break;
    }
    DwaResult r = dwa(s, params, in);
    run.blocked += r.blocked;
    Vec2 cmd{r.command.vx_mps, r.command.vy_mps};
    EXPECT_LE(sim::norm(cmd), s.max_speed_mps + 1e-9) << "step " << run.steps;
    EXPECT_LE(sim::norm(cmd - me.v), dv_max + 1e-9) << "step " << run.steps;
    Vec2 v_before = me.v;
    Command cmds[2] = {r.command, other};
    sim::step(s, w, cmds, {}, events);
    const auto& after = w.vehicles[0];
    EXPECT_FALSE(w.finished());
    EXPECT_LE(sim::norm(after.v), s.max_speed_mps + 1e-9) << "step " << run.steps;
    // A collision (the sim blocks the motion) sets the velocity to what was travelled.
    if (sim::norm(after.v - cmd) > 1e-9)
      ++run.clipped;
    else
      EXPECT_LE(sim::norm(after.v - v_before), dv_max + 1e-9) << "step " << run.steps;
    run.min_clearance_m = std::min(run.min_clearance_m, obstacle_clearance(s, after.p));
    run.min_gap_m = std::min(run.min_gap_m, sim::norm(after.p - w.vehicles[1].p) - 2 * s.vehicle_radius_m);
  }
  return run;
}

// A random point where the vehicle fits with room to spare.
Vec2 free_point(const Scenario& s, sim::Rng& rng) {
  for (;;) {
    Vec2 p{rng.uniform(0, s.width_m), rng.uniform(0, s.height_m)};
    if (obstacle_clearance(s, p) > 0.2) return p;
  }
}

TEST(Dwa, ReachesGoalsBehindTheCentreBlockWithoutTouchingAnything) {
  const auto s = paper();
  const DwaParams params;
  struct Trip {
    Vec2 from, to;
  };
  const Trip trips[] = {
      {{8.0, 7.5}, {14.0, 7.5}},   // head-on at the centre block, symmetric
      {{11.0, 4.5}, {11.0, 10.5}},  // across it vertically
      {{3.0, 7.5}, {19.0, 7.5}},
      {{2.0, 2.0}, {20.0, 13.0}},
      {{6.0, 13.5}, {16.0, 1.5}},
      {{16.5, 2.5}, {7.0, 13.4}},  // past both triangles
  };
  for (const auto& t : trips) {
    SCOPED_TRACE(::testing::Message() << "(" << t.from.x << ", " << t.from.y << ") -> (" << t.to.x << ", " << t.to.y << ")");
    ASSERT_GT(obstacle_clearance(s, t.from), 0.2);
    ASSERT_GT(obstacle_clearance(s, t.to), 0.2);
    auto w = world(s, t.from);
    // Bound: four times the straight-line time at full speed, plus the time to accelerate.
    const int bound = static_cast<int>(4 * sim::norm(t.to - t.from) / s.max_speed_mps / s.dt_s) + 20;
    Trace run = drive(s, w, t.to, bound);
    EXPECT_TRUE(run.reached) << "after " << run.steps << " steps, at " << w.vehicles[0].p.x << ", " << w.vehicles[0].p.y;
    EXPECT_GE(run.min_clearance_m, params.safety_margin_m - 1e-9);
    EXPECT_EQ(run.clipped, 0);
    EXPECT_EQ(run.blocked, 0);
  }
}

TEST(Dwa, AimsAtTheGoalWhenInSightAndAtACornerWhenNot) {
  const auto s = paper();
  Vec2 goal{14, 7.5};
  auto hidden = dwa(s, {}, {{8, 7.5}, {}, goal});
  EXPECT_FALSE(hidden.aim == goal);
  EXPECT_FALSE(s.obstacles[0].blocks_segment({8, 7.5}, hidden.aim));
  // The first corner of the way round the centre block (9.5..12.5 x 6..9), on its near side.
  EXPECT_LT(hidden.aim.x, 9.5);
  EXPECT_TRUE(hidden.aim.y < 6 || hidden.aim.y > 9);
  auto seen = dwa(s, {}, {{8, 7.5}, {}, {8, 4.0}});
  EXPECT_TRUE(seen.aim == (Vec2{8, 4.0}));
}

TEST(Dwa, StaysWithinSpeedAndAccelerationLimitsOnRandomTrips) {
  const auto s = paper();
  sim::Rng rng(11);
  auto w = world(s, free_point(s, rng));
  w.vehicles[0].v = {1.2, -0.9};
  int reached = 0;
  for (int trip = 0; trip < 12; ++trip) {
    Trace run = drive(s, w, free_point(s, rng), 600);
    reached += run.reached;
    EXPECT_EQ(run.clipped, 0) << "trip " << trip;
    EXPECT_GE(run.min_clearance_m, 0.05 - 1e-9) << "trip " << trip;
  }
  EXPECT_GE(reached, 11);
}

TEST(Dwa, AvoidsANeighbourCrossingItsPath) {
  const auto s = open_field();
  const Vec2 start{2, 10}, goal{18, 10};
  // Vehicle 2 crosses at 1 m/s, timed to meet vehicle 1 where their paths cross.
  const Vec2 other{10, 4.2}, other_v{0, 1};
  const Command other_cmd{0, 1};
  {
    auto w = world(s, start, {}, other, other_v);
    Trace blind = drive(s, w, goal, 400, /*see_neighbour=*/false, other_cmd);
    // The scenario is a real conflict: blind, vehicle 1 runs into vehicle 2.
    ASSERT_GT(blind.clipped, 0);
    ASSERT_LT(blind.min_gap_m, DwaParams{}.safety_margin_m);
  }
  auto w = world(s, start, {}, other, other_v);
  Trace run = drive(s, w, goal, 400, true, other_cmd);
  EXPECT_TRUE(run.reached) << "after " << run.steps << " steps";
  EXPECT_GE(run.min_gap_m, DwaParams{}.safety_margin_m - 1e-6);
  EXPECT_EQ(run.clipped, 0);
}

TEST(Dwa, StopsAtTheGoalAndStaysThere) {
  const auto s = open_field();
  for (Vec2 v0 : {Vec2{0, 0}, Vec2{0, 1.5}, Vec2{-1.0, 1.0}}) {
    auto w = world(s, {5, 5}, v0);
    const Vec2 goal{12, 9};
    Trace run = drive(s, w, goal, 300);
    ASSERT_TRUE(run.reached) << "after " << run.steps << " steps";
    const Vec2 at = w.vehicles[0].p;
    EXPECT_LE(sim::norm(goal - at), 0.1);
    // Twenty more planning steps: the command stays zero and the vehicle does not creep.
    sim::Rng rng(2);
    std::vector<msg::CombatEvent> events;
    for (int i = 0; i < 20; ++i) {
      auto r = dwa(s, {}, {w.vehicles[0].p, w.vehicles[0].v, goal});
      EXPECT_EQ(r.command.vx_mps, 0);
      EXPECT_EQ(r.command.vy_mps, 0);
      Command cmds[2] = {r.command, {}};
      sim::step(s, w, cmds, {}, events);
    }
    EXPECT_TRUE(w.vehicles[0].p == at);
    EXPECT_EQ(sim::norm(w.vehicles[0].v), 0);
  }
}

// A U-shaped obstacle with a slot 0.7 m wide and 2 m deep, open to the left (x < 10).
Scenario dead_end() {
  auto s = open_field();
  s.obstacles.push_back(Polygon({{10, 9.4}, {12.3, 9.4}, {12.3, 10.6}, {10, 10.6}, {10, 10.35}, {12, 10.35}, {12, 9.65}, {10, 9.65}}));
  return s;
}

TEST(Dwa, RushingIntoADeadEndIsBlockedAndBrakesAtFullDeceleration) {
  const auto s = dead_end();
  const double dv_max = s.max_accel_mps2 * s.dt_s;
  // 0.4 m short of the slot's end at full speed: braking needs about 0.8 m.
  auto w = world(s, {11.4, 10}, {1.5, 0});
  auto r = dwa(s, {}, {w.vehicles[0].p, w.vehicles[0].v, {11.8, 10}});
  ASSERT_TRUE(r.blocked);
  EXPECT_NEAR(r.command.vx_mps, 1.5 - dv_max, 1e-12);
  EXPECT_NEAR(r.command.vy_mps, 0, 1e-12);
  sim::Rng rng(3);
  std::vector<msg::CombatEvent> events;
  Command cmds[2] = {r.command, {}};
  sim::step(s, w, cmds, {}, events);
  EXPECT_NEAR(w.vehicles[0].v.x, 1.5 - dv_max, 1e-9);
  // With room to stop, the same vehicle is not blocked.
  auto roomy = dwa(s, {}, {{9.0, 10}, {1.5, 0}, {11.0, 10}});
  EXPECT_FALSE(roomy.blocked);
}

TEST(Dwa, LeavesADeadEndForAGoalBehindIt) {
  const auto s = dead_end();
  auto w = world(s, {11.5, 10});
  Trace run = drive(s, w, {13.5, 10}, 300);
  EXPECT_TRUE(run.reached) << "after " << run.steps << " steps, at " << w.vehicles[0].p.x << ", " << w.vehicles[0].p.y;
  EXPECT_GE(run.min_clearance_m, 0.05 - 1e-9);
  EXPECT_EQ(run.clipped, 0);
}

TEST(Dwa, IsDeterministicAndIgnoresFarNeighbours) {
  const auto s = paper();
  Neighbour far[3] = {{{20, 14}, {1, 0}}, {{1, 14}, {0, -1}}, {{20, 1}, {-1, 1}}};
  DwaInput in{{4, 4}, {0.5, 0.2}, {18, 12}, 0.1, {}};
  auto alone = dwa(s, {}, in);
  in.neighbours = far;
  auto crowd = dwa(s, {}, in);
  EXPECT_EQ(alone.command.vx_mps, crowd.command.vx_mps);
  EXPECT_EQ(alone.command.vy_mps, crowd.command.vy_mps);
  EXPECT_EQ(alone.score, crowd.score);
}

// The angle between a command's direction and the direction from `p` to `q`, in degrees.
double off_deg(const DwaResult& r, Vec2 p, Vec2 q) {
  Vec2 c{r.command.vx_mps, r.command.vy_mps}, d = q - p;
  return std::acos(std::clamp(sim::dot(c, d) / (sim::norm(c) * sim::norm(d)), -1.0, 1.0)) * 180 / M_PI;
}

// A vehicle at rest, holding, with an enemy coming at it from 47 degrees off its heading
// (seed 500087 of the validation set): DWA's neighbour prediction rules out every velocity
// toward the enemy, so without `face` it steps aside and is shot before it has turned.
TEST(Dwa, FacesAnApproachingEnemyInsteadOfSidesteppingIt) {
  const auto s = paper();
  const Vec2 me{4.48, 10.34}, enemy{5.76, 11.70};
  Neighbour nb[1] = {{enemy, {-1.0, -1.1}}};
  DwaInput in{me, {}, me + Vec2{0.255, 0.268}, 0.1, nb};  // Track's approach point
  in.yaw_rad = std::atan2(enemy.y - me.y, enemy.x - me.x) - 47 * M_PI / 180;
  auto aside = dwa(s, {}, in);
  EXPECT_GT(off_deg(aside, me, enemy), 20);
  in.face = enemy;
  auto facing = dwa(s, {}, in);
  EXPECT_LE(off_deg(facing, me, enemy), 20);  // a quarter of the 80 degree sector
  EXPECT_LE(std::hypot(facing.command.vx_mps, facing.command.vy_mps), s.max_accel_mps2 * s.dt_s + 1e-9);
}

// At its goal a vehicle stops; one that must face a point behind it creeps toward it instead,
// and one too fast to turn in a step brakes as it would have (the creep is out of reach).
TEST(Dwa, TurnsRoundByCreepingWhenStoppedAndOnlyWithinReach) {
  const auto s = paper();
  DwaInput in{{4, 4}, {}, {4, 4}, 0.1, {}};
  in.face = Vec2{3, 4};
  auto turn = dwa(s, {}, in);
  EXPECT_DOUBLE_EQ(turn.command.vx_mps, -kCreepMps);
  EXPECT_DOUBLE_EQ(turn.command.vy_mps, 0);
  in.face = Vec2{5, 4};  // already facing it (yaw 0): it stays
  auto stay = dwa(s, {}, in);
  EXPECT_EQ(stay.command.vx_mps, 0);
  EXPECT_EQ(stay.command.vy_mps, 0);
  in.v = {1.5, 0};
  in.face = Vec2{3, 4};
  auto brake = dwa(s, {}, in);
  EXPECT_NEAR(brake.command.vx_mps, 1.5 - s.max_accel_mps2 * s.dt_s, 1e-9);
}

TEST(Dwa, AllocatesNothing) {
  const auto s = paper();
  Neighbour nb[20];
  for (int i = 0; i < 20; ++i) nb[i] = {{6.0 + 0.5 * i, 5.0}, {0.3, -0.2}};
  // Guided round the centre block (the visibility search runs), with neighbours.
  DwaInput in{{8, 7.5}, {1.0, 0.3}, {14, 7.5}, 0.1, nb};
  const long before = g_allocations;
  auto r = dwa(s, {}, in);
  EXPECT_EQ(g_allocations, before);
  EXPECT_FALSE(r.aim == in.goal);
  std::vector<double> probe(8, r.score);  // the counter does see allocations
  EXPECT_GT(g_allocations, before);
  EXPECT_EQ(probe[7], r.score);
}

}  // namespace
}  // namespace swarm::agent
