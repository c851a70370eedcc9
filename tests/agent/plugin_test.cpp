// Decider plugins (swarm/agent/plugin_abi.hpp): loaded, obeyed, checked like any P, refused
// when built for another interface version or without the symbols; a whole match on one.
#include <gtest/gtest.h>

#include "support/errors.hpp"
#include "swarm/agent/decider.hpp"
#include "swarm/agent/match.hpp"
#include "swarm/agent/player.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::agent {
namespace {

const std::string kDir = SWARM_TEST_PLUGIN_DIR;

sim::Scenario paper() { return sim::load_scenario(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml"); }

std::unique_ptr<Decider> plugin_decider(const std::string& name) {
  DeciderConfig c;
  c.plugin = DeciderPlugin::load(kDir + "/libswarm_test_plugin_" + name + ".so");
  return make_decider(DeciderKind::plugin, c);
}

Conditions threatened() {
  Conditions c;
  c.visible_enemies = 1;
  c.threats = 1;
  c.missiles = 0;  // unarmed and threatened: the rule template escapes
  c.nearest_enemy_m = 1.0;
  return c;
}

TEST(Plugin, ItsMatrixIsObeyed) {
  auto d = plugin_decider("stay");
  // The rule template would escape a threat; the plugin's identity P keeps Track.
  EXPECT_EQ(make_decider(DeciderKind::pfsm_rl)->decide(paper(), threatened(), State::track), State::escape);
  EXPECT_EQ(d->decide(paper(), threatened(), State::track), State::track);
  ASSERT_TRUE(d->last_matrix());
  EXPECT_EQ(at(*d->last_matrix(), State::track, State::track), 1.0f);
  EXPECT_EQ(d->rejected_matrices(), 0u);
  EXPECT_EQ(d->kind(), DeciderKind::plugin);
}

TEST(Plugin, AMatrixAgainstTheMaskIsRejectedAndCounted) {
  auto d = plugin_decider("invalid");
  EXPECT_EQ(d->decide(paper(), threatened(), State::track), State::escape);  // P^t's choice
  EXPECT_EQ(d->rejected_matrices(), 1u);
  EXPECT_FALSE(d->last_rejection().empty());
}

TEST(Plugin, DecliningADecisionFallsBackToTheTemplateUncounted) {
  auto d = plugin_decider("decline");
  EXPECT_EQ(d->decide(paper(), threatened(), State::track), State::escape);
  EXPECT_EQ(d->rejected_matrices(), 0u);
}

TEST(Plugin, AnotherInterfaceVersionIsRefusedNamingBoth) {
  EXPECT_ERROR_HAS(DeciderPlugin::load(kDir + "/libswarm_test_plugin_v99.so"),
                   "built for decider interface version 99, this swarm has version 1");
}

TEST(Plugin, AFileThatIsNoPluginIsRefused) {
  EXPECT_ERROR_HAS(DeciderPlugin::load(SWARM_SOURCE_DIR "/deploy/scenarios/paper-3v3.yaml"), "cannot load it");
  EXPECT_ERROR_HAS(DeciderPlugin::load(kDir + "/nope.so"), "nope.so: no such file");
  EXPECT_ERROR_HAS(make_decider(DeciderKind::plugin), "needs its plugin");
}

TEST(Plugin, TheSpecNamesItsLibrary) {
  auto p = parse_player("plugin:lib/x.so");
  EXPECT_EQ(p.decider, DeciderKind::plugin);
  EXPECT_EQ(p.plugin_file, "lib/x.so");
  EXPECT_EQ(p.label(), "plugin:lib/x.so");
  EXPECT_ERROR_HAS(parse_player("plugin"), "needs its shared library: plugin:PATH");
}

TEST(Plugin, AWholeMatchRunsOnOne) {
  MatchOptions m;
  m.seed = 5;
  m.red.decider = DeciderKind::plugin;
  m.red.decider_config.plugin = DeciderPlugin::load(kDir + "/libswarm_test_plugin_stay.so");
  m.blue.decider = DeciderKind::fsm;
  auto r = play_match(paper(), m);
  EXPECT_GT(r.ticks, 0u);
  EXPECT_NE(r.outcome, msg::MatchOutcome::none);
}

}  // namespace
}  // namespace swarm::agent
