// Fairness under a team swap (issue #21): a scenario and its mirror image (the arena turned
// half a turn, the colours swapped) played on the same seed, each team keeping its own random
// stream (sim::MatchSeeds), are mirror images of each other, step by step in the world and
// outcome by outcome in whole matches of every decider.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "swarm/agent/match.hpp"
#include "swarm/sim/rng.hpp"
#include "swarm/sim/world.hpp"

namespace swarm {
namespace {

sim::Scenario paper(int size) {
  auto s = sim::load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml");
  s.red.count = s.blue.count = size;
  return s;
}

// Where vehicle `i` (index) of `s` is in the mirror: red's k-th is blue's k-th and back.
std::size_t mirror_index(const sim::Scenario& s, std::size_t i) {
  const auto red = static_cast<std::size_t>(s.red.count), blue = static_cast<std::size_t>(s.blue.count);
  return i < red ? blue + i : i - red;
}

msg::MatchOutcome swapped(msg::MatchOutcome o) {
  if (o == msg::MatchOutcome::red_win) return msg::MatchOutcome::blue_win;
  if (o == msg::MatchOutcome::blue_win) return msg::MatchOutcome::red_win;
  return o;
}

TEST(Mirror, ThePaperArenaIsPointSymmetric) {
  auto s = paper(3);
  auto m = sim::mirrored(s);
  auto vertex_set = [](const sim::Polygon& p) {
    std::set<std::pair<double, double>> v;
    for (auto q : p.vertices()) v.insert({q.x, q.y});
    return v;
  };
  std::set<std::set<std::pair<double, double>>> a, b;
  for (const auto& o : s.obstacles) a.insert(vertex_set(o));
  for (const auto& o : m.obstacles) b.insert(vertex_set(o));
  EXPECT_EQ(a, b);
  ASSERT_EQ(m.red.start.size(), 1u);
  ASSERT_EQ(m.blue.start.size(), 1u);
  EXPECT_EQ(m.red.start[0].box.min, s.red.start[0].box.min);
  EXPECT_EQ(m.red.start[0].box.max, s.red.start[0].box.max);
  EXPECT_EQ(m.blue.start[0].box.min, s.blue.start[0].box.min);
  EXPECT_EQ(m.blue.start[0].box.max, s.blue.start[0].box.max);
}

// The world alone: mirrored commands and shots give the mirror image at every step, exactly.
TEST(Mirror, TheWorldStepsAsItsMirrorImage) {
  for (double hit : {1.0, 0.5}) {
    auto s = paper(5);
    s.hit_probability = hit;
    s.missile_speed_mps = hit < 1 ? 3.0 : 0.0;  // flying missiles too
    auto m = sim::mirrored(s);
    sim::Rng script(5);
    const auto seeds = sim::MatchSeeds::of(11);
    auto a = sim::initial_world(s, seeds), b = sim::initial_world(m, seeds.swapped());
    const std::size_t n = a.vehicles.size();
    std::vector<msg::CombatEvent> ea, eb;
    int kills = 0;
    for (int t = 0; t < 400 && !a.finished(); ++t) {
      for (std::size_t i = 0; i < n; ++i) {
        const auto& va = a.vehicles[i];
        const auto& vb = b.vehicles[mirror_index(s, i)];
        ASSERT_EQ(va.alive, vb.alive) << "tick " << t << " vehicle " << va.id;
        ASSERT_EQ(va.missiles, vb.missiles);
        ASSERT_EQ(s.width_m - va.p.x, vb.p.x) << "tick " << t << " vehicle " << va.id;
        ASSERT_EQ(s.height_m - va.p.y, vb.p.y) << "tick " << t << " vehicle " << va.id;
        ASSERT_EQ(-va.v.x, vb.v.x);
        ASSERT_EQ(-va.v.y, vb.v.y);
      }
      std::vector<sim::Command> ca(n), cb(n);
      std::vector<sim::FireRequest> fa, fb;
      for (std::size_t i = 0; i < n; ++i) {
        // Towards the nearest enemy with noise: crowds, collisions and fights.
        const auto& v = a.vehicles[i];
        sim::Vec2 to{script.uniform(-1, 1), script.uniform(-1, 1)};
        double best = INFINITY;
        for (const auto& e : a.vehicles)
          if (e.alive && e.team != v.team && sim::norm(e.p - v.p) < best) {
            best = sim::norm(e.p - v.p);
            to = e.p - v.p + sim::Vec2{script.uniform(-1, 1), script.uniform(-1, 1)};
          }
        ca[i] = {to.x, to.y};
        cb[mirror_index(s, i)] = {-to.x, -to.y};
        for (std::size_t j = 0; j < n; ++j)
          if (a.vehicles[j].team != v.team && sim::shot_rejection(s, a, v.id, a.vehicles[j].id).empty()) {
            fa.push_back({v.id, a.vehicles[j].id});
            fb.push_back({b.vehicles[mirror_index(s, i)].id, b.vehicles[mirror_index(s, j)].id});
            break;
          }
      }
      sim::step(s, a, ca, fa, ea);
      sim::step(m, b, cb, fb, eb);
    }
    for (const auto& e : ea) kills += e.kind == msg::CombatEventKind::kill;
    EXPECT_GT(kills, 0) << "the script must fight for the test to mean something";
    EXPECT_EQ(b.outcome, swapped(a.outcome));
    EXPECT_EQ(a.tick, b.tick);
  }
}

agent::MatchOptions recording(agent::MatchOptions o, std::vector<sim::WorldState>& worlds) {
  o.on_step = [&worlds](const sim::WorldState& w) { worlds.push_back(w); };
  return o;
}

// The first step where `b` is not the mirror image of `a`, for the failure message.
std::string first_difference(const sim::Scenario& s, const std::vector<sim::WorldState>& a,
                             const std::vector<sim::WorldState>& b) {
  for (std::size_t t = 0; t < std::min(a.size(), b.size()); ++t)
    for (std::size_t i = 0; i < a[t].vehicles.size(); ++i) {
      const auto& va = a[t].vehicles[i];
      const auto& vb = b[t].vehicles[mirror_index(s, i)];
      if (va.alive != vb.alive || s.width_m - va.p.x != vb.p.x || s.height_m - va.p.y != vb.p.y || -va.v.x != vb.v.x ||
          -va.v.y != vb.v.y)
        return fmt::format("step {} vehicle {}: ({:.17g}, {:.17g}) v ({:.17g}, {:.17g}) vs mirror ({:.17g}, {:.17g}) v ({:.17g}, {:.17g})",
                           t + 1, va.id, va.p.x, va.p.y, va.v.x, va.v.y, s.width_m - vb.p.x, s.height_m - vb.p.y, -vb.v.x,
                           -vb.v.y);
    }
  return a.size() == b.size() ? "mirror images throughout" : "lengths differ";
}

// Whole matches: every decider against itself, on the same seeds of a scenario and its
// mirror (each team with its own random stream): the mirrored outcome after the same number
// of steps.
void expect_mirrored_matches(const sim::Scenario& base, std::initializer_list<int> sizes, std::uint64_t seeds) {
  for (auto d : {agent::DeciderKind::fsm, agent::DeciderKind::ifelse, agent::DeciderKind::pfsm_drl,
                 agent::DeciderKind::pfsm_rl}) {
    int decided = 0;
    for (int size : sizes) {
      auto s = base;
      s.red.count = s.blue.count = size;
      auto m = sim::mirrored(s);
      agent::MatchOptions o;
      o.red.decider = o.blue.decider = d;
      for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
        o.seed = seed;
        std::vector<sim::WorldState> wa, wb;
        auto a = agent::play_match(s, recording(o, wa));
        auto mo = o;
        mo.seeds = sim::MatchSeeds::of(seed).swapped();  // each team keeps its own stream
        auto b = agent::play_match(m, recording(mo, wb));
        SCOPED_TRACE(::testing::Message() << s.name << " " << agent::to_string(d) << " " << size << "v" << size
                                          << " seed " << seed << ": " << first_difference(s, wa, wb));
        EXPECT_EQ(b.outcome, swapped(a.outcome));
        EXPECT_EQ(a.ticks, b.ticks);
        EXPECT_EQ(a.red.shots, b.blue.shots);
        EXPECT_EQ(a.blue.alive, b.red.alive);
        decided += a.outcome != msg::MatchOutcome::draw;
      }
    }
    EXPECT_GT(decided, 0) << base.name << " " << agent::to_string(d) << ": the test means more with decided matches";
  }
}

TEST(Mirror, MatchesOfEveryDeciderEndMirrored) { expect_mirrored_matches(paper(3), {3, 5, 10}, 10); }

// Several start regions with headings, interleaving with the other team's (issue #21), and
// a larger arena of another layout.
TEST(Mirror, MatchesOnMixedStartsAndALargerArenaEndMirrored) {
  for (const char* name : {"mixed-22x15", "arena-30x20"})
    expect_mirrored_matches(sim::load_scenario(fmt::format(SWARM_SOURCE_DIR "/deploy/scenarios/{}.yaml", name)), {3, 5}, 4);
}

}  // namespace
}  // namespace swarm
