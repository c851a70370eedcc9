// The PFSM and the four deciders in hand-made situations.
#include "swarm/agent/decider.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "swarm/agent/metrics.hpp"
#include "swarm/core/error.hpp"
#include "swarm/sim/rng.hpp"

namespace swarm::agent {
namespace {

sim::Scenario paper() { return sim::Scenario{}; }

Conditions random_conditions(sim::Rng& r) {
  Conditions c;
  c.visible_enemies = static_cast<int>(r.uniform(0, 4));
  c.nearest_enemy_m = c.visible_enemies ? r.uniform(0.3, 2.0) : INFINITY;
  c.shot_ready = c.visible_enemies && r.uniform() < 0.5;
  c.threats = c.visible_enemies ? static_cast<int>(r.uniform(0, c.visible_enemies + 1)) : 0;
  c.missiles = static_cast<int>(r.uniform(0, 3));
  c.allies_near = static_cast<int>(r.uniform(0, 3));
  c.outnumbered = c.visible_enemies > c.allies_near + 1;
  c.help_requested = r.uniform() < 0.3;
  return c;
}

TEST(Pfsm, StepIsTheArgmaxOverAllowedSuccessors) {
  Matrix p{};
  for (State s : kAllStates) at(p, s, s) = 1;
  at(p, State::search, State::search) = 0.2f;
  at(p, State::search, State::track) = 0.5f;
  at(p, State::search, State::escape) = 0.3f;
  EXPECT_EQ(check_matrix(p), "");
  EXPECT_EQ(pfsm_step(p, State::search), State::track);
  EXPECT_EQ(pfsm_step(p, State::track), State::track);
  // a tie between staying and moving stays
  at(p, State::search, State::track) = 0.3f;
  at(p, State::search, State::search) = 0.4f;
  EXPECT_EQ(pfsm_step(p, State::search), State::search);
}

TEST(Pfsm, BadMatricesAreNamed) {
  Matrix p{};
  for (State s : kAllStates) at(p, s, s) = 1;
  auto bad = p;
  at(bad, State::track, State::track) = NAN;
  EXPECT_EQ(check_matrix(bad), "P(track, track) is not finite");
  bad = p;
  at(bad, State::escape, State::escape) = 0.5f;
  EXPECT_EQ(check_matrix(bad), "row escape sums to 0.5, not 1");
  bad = p;
  at(bad, State::search, State::search) = 0.4f;
  at(bad, State::search, State::cooperate) = 0.6f;
  EXPECT_NE(check_matrix(bad).find("forbidden transition"), std::string::npos);
  bad = p;
  at(bad, State::support, State::support) = 1.5f;
  at(bad, State::support, State::search) = -0.5f;
  EXPECT_NE(check_matrix(bad).find("outside [0, 1]"), std::string::npos);
}

TEST(Pfsm, TheRuleTemplateIsAValidMatrixEverywhere) {
  sim::Rng r(1);
  for (int i = 0; i < 2000; ++i) ASSERT_EQ(check_matrix(rule_template(random_conditions(r))), "");
}

TEST(Deciders, EveryDeciderRespectsTheMask) {
  sim::Rng r(2);
  for (auto kind : {DeciderKind::pfsm_drl, DeciderKind::pfsm_rl, DeciderKind::fsm, DeciderKind::ifelse}) {
    auto d = make_decider(kind);
    for (int i = 0; i < 3000; ++i) {
      State from = kAllStates[static_cast<std::size_t>(r.uniform(0, 5))];
      State to = d->decide(paper(), random_conditions(r), from);
      ASSERT_TRUE(allowed(from, to)) << to_string(kind) << ": " << name(from) << " -> " << name(to);
    }
  }
}

TEST(Deciders, ABadMatrixIsRejectedCountedAndReplacedByTheTemplate) {
  auto external = std::make_shared<ExternalMatrix>(1.0);
  DeciderConfig cfg;
  cfg.external = external;
  auto d = make_decider(DeciderKind::pfsm_drl, cfg);
  Conditions c;
  c.visible_enemies = 1;
  c.missiles = 2;
  c.shot_ready = true;
  // a P that says "escape" from search, but with a NaN elsewhere
  Matrix p{};
  for (State s : kAllStates) at(p, s, s) = 1;
  at(p, State::search, State::search) = 0;
  at(p, State::search, State::escape) = 1;
  at(p, State::support, State::support) = NAN;
  external->set(p, 0);
  external->now(0.1);
  EXPECT_EQ(d->decide(paper(), c, State::search), pfsm_step(rule_template(c), State::search));
  EXPECT_EQ(d->decide(paper(), c, State::search), State::track) << "P^t tracks a visible enemy";
  EXPECT_EQ(d->rejected_matrices(), 2u);
  EXPECT_EQ(d->last_rejection(), "P(support, support) is not finite");
  // a good P is obeyed
  at(p, State::support, State::support) = 1;
  external->set(p, 0.2);
  external->now(0.3);
  EXPECT_EQ(d->decide(paper(), c, State::search), State::escape);
  // a stale one is not (and is not counted as bad)
  external->now(5);
  EXPECT_EQ(d->decide(paper(), c, State::search), State::track);
  EXPECT_EQ(d->rejected_matrices(), 2u);
}

// Two enemies alternate: one moment the near one has us in its sector, the next only the far
// one is in view and nothing threatens us.
std::vector<Conditions> alternating_threat(int n) {
  std::vector<Conditions> seq;
  for (int i = 0; i < n; ++i) {
    Conditions c;
    c.missiles = 2;
    c.allies_near = 1;
    c.visible_enemies = i % 2 ? 1 : 2;
    c.threats = i % 2 ? 0 : 1;
    c.shot_ready = i % 2;
    seq.push_back(c);
  }
  return seq;
}

int switches(Decider& d, const std::vector<Conditions>& seq, State start) {
  int n = 0;
  State s = start;
  for (const auto& c : seq) {
    State next = d.decide(paper(), c, s);
    n += next != s;
    s = next;
  }
  return n;
}

TEST(Deciders, TheFsmJittersBetweenTrackAndEscapeThePfsmDoesNot) {
  auto seq = alternating_threat(20);
  auto fsm = make_decider(DeciderKind::fsm);
  auto pfsm = make_decider(DeciderKind::pfsm_drl);
  EXPECT_GE(switches(*fsm, seq, State::track), 18);
  EXPECT_LE(switches(*pfsm, seq, State::track), 1);
}

TEST(Deciders, IfElseIsStateless) {
  auto d = make_decider(DeciderKind::ifelse);
  sim::Rng r(4);
  for (int i = 0; i < 500; ++i) {
    auto c = random_conditions(r);
    State want = stateless_rule(c);
    for (State from : kAllStates) {
      if (allowed(from, want)) {
        ASSERT_EQ(d->decide(paper(), c, from), want);
      }
    }
  }
}

TEST(Deciders, LinearPolicyRoundTripsAndBadFilesAreLocated) {
  LinearPolicy p;
  sim::Rng r(5);
  for (auto& row : p.w)
    for (auto& v : row) v = static_cast<float>(r.uniform(-1, 1));
  auto path = (std::filesystem::temp_directory_path() / "swarm_policy_test.txt").string();
  save_linear_policy(p, path);
  auto q = load_linear_policy(path);
  EXPECT_EQ(q.w, p.w);
  std::array<float, kFeatures> f{};
  EXPECT_EQ(check_matrix(p.matrix(f)), "");
  {
    std::ofstream out(path);
    out << "swarm-linear-policy 1 " << kFeatures << "\n1 2 3\n";
  }
  try {
    load_linear_policy(path);
    FAIL() << "accepted a short row";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: value 4 is missing"), std::string::npos) << e.what();
  }
  // An extra value on a row, an extra row, trailing text after the header: refused, located.
  auto good = [&] {
    std::ifstream in(path + ".good");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  save_linear_policy(p, path + ".good");
  auto refused = [&](const std::string& text, const std::string& where) {
    std::ofstream(path) << text;
    try {
      load_linear_policy(path);
      ADD_FAILURE() << "accepted: " << where;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path + where), std::string::npos) << e.what();
    }
  };
  const std::string text = good();
  const auto first_row_end = text.find('\n', text.find('\n') + 1);
  refused(text.substr(0, first_row_end) + " 7" + text.substr(first_row_end), ":2: more than 9 values");
  refused(text + text.substr(text.find('\n') + 1, first_row_end - text.find('\n')), ":27: more than 25 rows");
  refused("swarm-linear-policy 1 8 extra\n", ":1: unexpected 'extra' after the header");
  std::ofstream(path) << text << "\n  \n";  // blank lines after the rows are fine
  EXPECT_EQ(load_linear_policy(path).w, p.w);
  std::filesystem::remove(path + ".good");
  std::filesystem::remove(path);
  EXPECT_THROW(parse_decider("mcts"), Error);
  EXPECT_EQ(parse_decider("pfsm-rl"), DeciderKind::pfsm_rl);
}

TEST(Metrics, SwitchesOscillationsDeadlockAndStalls) {
  BehaviourMetrics m;
  // 0-1 s track, 1.0 escape, 1.5 back to track (oscillation), then in search for 3 s while
  // the rules want track, not moving with an enemy in view. Search was chosen against that
  // very advice: overridden beyond the 1 s grace (2 s), not a deadlock.
  double t = 0;
  for (; t < 1.0; t += 0.1) m.add(t, State::track, 1, true, State::track);
  for (; t < 1.5; t += 0.1) m.add(t, State::escape, 1, true, State::escape);
  for (; t < 2.0; t += 0.1) m.add(t, State::track, 1, true, State::track);
  for (; t < 5.05; t += 0.1) m.add(t, State::search, 0, true, State::track);
  auto f = m.figures();
  EXPECT_EQ(f.switches, 3);
  EXPECT_EQ(f.oscillations, 1);
  EXPECT_NEAR(f.alive_s, 5.0, 0.11);
  EXPECT_NEAR(f.overridden_fraction, 2.0 / 5.0, 0.05);
  EXPECT_EQ(f.deadlock_fraction, 0.0);
  EXPECT_NEAR(f.stalled_fraction, 3.0 / 5.0, 0.05);
  EXPECT_NEAR(f.switches_per_min, 3 / (5.0 / 60), 1.5);
}

TEST(Metrics, ADeadlockIsNotReactingWhenTheAdviceChanges) {
  // Track chosen with the rules; the enemy gone at 1 s, the rules say search, the agent stays
  // in track for 4 s: a deadlock beyond the grace (3 s of 5).
  BehaviourMetrics stuck;
  double t = 0;
  for (; t < 0.95; t += 0.1) stuck.add(t, State::track, 1, true, State::track);
  for (; t < 5.05; t += 0.1) stuck.add(t, State::track, 1, false, State::search);
  auto f = stuck.figures();
  EXPECT_NEAR(f.deadlock_fraction, 3.0 / 5.0, 0.05);
  EXPECT_NEAR(f.overridden_fraction, 3.0 / 5.0, 0.05);
  // An ambush: escape chosen while the rules say search, held 3 s (overridden, not a
  // deadlock), an enemy in view at 3 s (the rules: track), track taken after 0.5 s.
  BehaviourMetrics ambush;
  t = 0;
  for (; t < 2.95; t += 0.1) ambush.add(t, State::escape, 0, false, State::search);
  for (; t < 3.45; t += 0.1) ambush.add(t, State::escape, 0, true, State::track);
  for (; t < 5.05; t += 0.1) ambush.add(t, State::track, 1, true, State::track);
  f = ambush.figures();
  EXPECT_EQ(f.deadlock_fraction, 0.0);
  EXPECT_NEAR(f.overridden_fraction, 2.5 / 5.0, 0.05);  // 1-3.5 s: the rules wanted out all along
  // The same ambush that does not spring: the enemy in view from 3 s on, escape held.
  BehaviourMetrics asleep;
  t = 0;
  for (; t < 2.95; t += 0.1) asleep.add(t, State::escape, 0, false, State::search);
  for (; t < 5.05; t += 0.1) asleep.add(t, State::escape, 0, true, State::track);
  f = asleep.figures();
  EXPECT_NEAR(f.deadlock_fraction, 1.0 / 5.0, 0.05);
}

}  // namespace
}  // namespace swarm::agent
