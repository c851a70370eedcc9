// The Search action's sweep: where the planning points of a team's agents lead.
#include "swarm/agent/actions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace swarm::agent {
namespace {

// The planning points agent `id` of a red team whose live members are `alive` heads for, in
// order, over `legs` legs (each reached before the next is asked for).
std::vector<sim::Vec2> sweep(const sim::Scenario& s, std::uint16_t id, const std::vector<std::uint16_t>& alive,
                             int rank, int team_size, int legs) {
  Perception p;
  p.id = id;
  p.team = msg::Team::red;
  for (auto m : alive) p.teammates.push_back({m, msg::Team::red, {}, {}});
  ActionMemory memory;
  std::vector<sim::Vec2> goals;
  for (int k = 0; k < legs; ++k) {
    Action a = act(s, State::search, p, conditions(s, p), rank, team_size, memory);
    goals.push_back(a.goal);
    p.p = a.goal;  // reached: the next call moves on to the next planning point
  }
  return goals;
}

// How much of the arena's height (metres) no planning point of any of the agents comes within
// the detection radius of.
double unswept(const sim::Scenario& s, const std::vector<std::vector<sim::Vec2>>& paths) {
  double missed = 0;
  for (double y = s.vehicle_radius_m; y <= s.height_m - s.vehicle_radius_m; y += 0.05) {
    bool seen = false;
    for (const auto& path : paths)
      for (const auto& g : path) seen = seen || std::abs(g.y - y) <= s.detection_radius_m;
    if (!seen) missed += 0.05;
  }
  return missed;
}

TEST(Search, ALoneSurvivorSweepsTheWholeHeight) {
  sim::Scenario s;  // 22 m x 15 m, r_d 2 m, no obstacles
  // Agent 3 of a team of 3 whose teammates 1 and 2 are destroyed: its lane is the arena.
  auto path = sweep(s, 3, {3}, 2, 3, 16);
  EXPECT_EQ(unswept(s, {path}), 0);
  // Legs alternate sides of the arena (the width is swept on every leg).
  for (std::size_t k = 1; k < path.size(); ++k) EXPECT_GT(std::abs(path[k].x - path[k - 1].x), s.width_m / 2);
}

TEST(Search, LanesAreSharedAmongTheLiveTeammatesOnly) {
  sim::Scenario s;
  // All three alive: agents 1 and 3 keep to the bottom and the top third.
  auto full1 = sweep(s, 1, {1, 2, 3}, 0, 3, 8), full3 = sweep(s, 3, {1, 2, 3}, 2, 3, 8);
  for (const auto& g : full1) EXPECT_LT(g.y, s.height_m / 3);
  for (const auto& g : full3) EXPECT_GT(g.y, 2 * s.height_m / 3);
  // Agent 2 destroyed: the two survivors split the height between them.
  auto half1 = sweep(s, 1, {1, 3}, 0, 3, 8), half3 = sweep(s, 3, {1, 3}, 2, 3, 8);
  for (const auto& g : half1) EXPECT_LE(g.y, s.height_m / 2);
  for (const auto& g : half3) EXPECT_GE(g.y, s.height_m / 2);
  EXPECT_EQ(unswept(s, {half1, half3}), 0);
}

}  // namespace
}  // namespace swarm::agent
