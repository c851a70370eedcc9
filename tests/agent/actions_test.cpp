// The Search action: the team's search map (where the enemy may be) and the hunt for an
// enemy a teammate sees.
#include "swarm/agent/actions.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm::agent {
namespace {

sim::Scenario open_arena() { return sim::Scenario{}; }  // 22 m x 15 m, r_d 2 m, no obstacles

Perception at(msg::Team team, sim::Vec2 p, std::uint16_t id = 1) {
  Perception q;
  q.id = id;
  q.team = team;
  q.p = p;
  q.teammates.push_back({id, team, p, {}});
  return q;
}

// One step of what AgentCore::tick does with the map before it acts.
void step(const sim::Scenario& s, SearchMap& m, const Perception& p, double t) {
  m.spread(s, p, t);
  for (const auto& mate : p.teammates) m.see(s, mate.p);
}

TEST(SearchMap, TheEnemyIsFirstLookedForInItsStartRegion) {
  auto s = open_arena();
  SearchMap m;
  auto p = at(msg::Team::red, {3, 7});
  step(s, m, p, 0);
  auto g = m.goal(s, p);
  EXPECT_TRUE(s.blue.starts_at(g)) << g.x << ", " << g.y;
  EXPECT_EQ(m.weight(s, {3, 7}), 0);  // nobody is where I look
}

TEST(SearchMap, LookingClearsACellAndTheTargetMovesOn) {
  auto s = open_arena();
  SearchMap m;
  auto p = at(msg::Team::red, {3, 7});
  step(s, m, p, 0);
  auto g = m.goal(s, p);
  EXPECT_GT(m.weight(s, g), 0);
  p = at(msg::Team::red, g);  // went there, saw nothing
  step(s, m, p, 0.1);
  EXPECT_EQ(m.weight(s, g), 0);
  auto next = m.goal(s, p);
  EXPECT_GT(sim::norm(next - g), 1.0);
}

TEST(SearchMap, ASightingIsFollowedUpAndSpreadsWithTime) {
  auto s = open_arena();
  SearchMap m;
  auto p = at(msg::Team::red, {3, 7});
  step(s, m, p, 0);
  for (double x = 13; x <= 21; x += 1)  // the enemy's region looked through: nothing there
    for (double y = 1; y <= 14; y += 1) m.see(s, {x, y});
  m.sighted(s, {11, 2});  // a teammate saw one here
  EXPECT_GE(m.weight(s, {11, 2}), 1.0);
  EXPECT_LT(sim::norm(m.goal(s, p) - sim::Vec2{11, 2}), 2.0);
  const double before = m.weight(s, {13, 2});
  step(s, m, p, 3.0);  // 3 s later it may have moved on
  EXPECT_GT(m.weight(s, {13, 2}), before);
  EXPECT_LT(m.weight(s, {11, 2}), 1.0);
}

TEST(SearchMap, EitherSideSearchesTheMirrorImage) {
  auto s = open_arena();
  SearchMap red, blue;
  auto pr = at(msg::Team::red, {3, 5}), pb = at(msg::Team::blue, {19, 10});
  for (int k = 0; k < 40; ++k) {
    double t = 0.1 * k;
    step(s, red, pr, t);
    step(s, blue, pb, t);
    auto gr = red.goal(s, pr), gb = blue.goal(s, pb);
    ASSERT_NEAR(gb.x, s.width_m - gr.x, 1e-9) << "step " << k;
    ASSERT_NEAR(gb.y, s.height_m - gr.y, 1e-9) << "step " << k;
    sim::Vec2 d = gr - pr.p;
    pr.p = pr.teammates[0].p = pr.p + d * (0.15 / std::max(0.15, sim::norm(d)));
    pb.p = pb.teammates[0].p = sim::Vec2{s.width_m - pr.p.x, s.height_m - pr.p.y};
  }
}

TEST(Search, AnEnemyATeammateSeesIsHunted) {
  auto s = open_arena();
  ActionMemory memory;
  auto p = at(msg::Team::red, {3, 7});
  p.known.push_back({9, msg::Team::blue, {8, 12}, {}});
  step(s, memory.map, p, 0);
  auto a = act(s, State::search, p, conditions(s, p), memory);
  EXPECT_LT(sim::norm(a.goal - sim::Vec2{8, 12}), s.attack_radius_m);
}

}  // namespace
}  // namespace swarm::agent
