// A run's results (swarm/launch/results.hpp): gathered from the bridge's and the agents' log
// lines, written as JSON and read back as written; a damaged log line is left out and named,
// a damaged file is refused naming the field.
#include <gtest/gtest.h>

#include <fstream>

#include "support/errors.hpp"
#include "support/temp_files.hpp"
#include "swarm/launch/results.hpp"

namespace swarm::launch {
namespace {

const std::string kMatch1 =
    "match 1 seed 7 outcome OUTCOME_RED_WIN ticks 163 hash 00ab sim_s 16.3 red_alive 1 blue_alive 0 red_shots 3 "
    "blue_shots 2 late_ticks 0 commands_due 978 late_commands 0 deadline_missed 0 commands 978\n";
const std::string kMatch2 =
    "match 2 seed 8 outcome OUTCOME_DRAW ticks 512 hash 00cd sim_s 51.2 red_alive 1 blue_alive 1 red_shots 2 "
    "blue_shots 2 late_ticks 3 commands_due 3072 late_commands 5 deadline_missed 0 commands 3070\n";

std::string figures(int match, int id, const std::string& team, double switches) {
  return "figures " + std::to_string(match) + " id " + std::to_string(id) + " team " + team +
         " decider pfsm-drl alive_s 16.30 switches_per_min " + std::to_string(switches) +
         " oscillations 1 deadlock 0.0100 stalled 0.0000 rejected_p 0 overridden 0.8500\n";
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

Manifest manifest() {
  Manifest m;
  m.name = "3v3-pfsm";
  m.matches = 2;
  m.seed = 7;
  m.red = {"pfsm-drl", "", "deploy/models/pfsm-drl.pt", ""};
  return m;
}

TEST(Results, GathersTheBridgesMatchesWithEveryAgentsFigures) {
  test::TempDir d;
  write(d.file("bridge.log"), "[info] bridge: starting\n" + kMatch1 + kMatch2);
  write(d.file("agent-01.log"), figures(1, 1, "red", 2.5) + "[info] noise\n" + figures(2, 1, "red", 3.0));
  write(d.file("agent-04.log"), figures(1, 4, "blue", 9.0));
  auto r = gather_results(manifest(), d.file("bridge.log"), {d.file("agent-01.log"), d.file("agent-04.log")});
  ASSERT_EQ(r.matches.size(), 2u);
  EXPECT_TRUE(r.skipped.empty());
  const auto& m1 = r.matches[0];
  EXPECT_EQ(m1.match, 1u);
  EXPECT_EQ(m1.seed, 7u);
  EXPECT_EQ(m1.outcome, "red_win");
  EXPECT_EQ(m1.ticks, 163u);
  EXPECT_DOUBLE_EQ(m1.sim_s, 16.3);
  EXPECT_EQ(m1.red_alive, 1);
  EXPECT_EQ(m1.blue_shots, 2);
  EXPECT_EQ(m1.commands_due, 978);
  ASSERT_EQ(m1.agents.size(), 2u);
  EXPECT_EQ(m1.agents[0].team, "red");
  EXPECT_DOUBLE_EQ(m1.agents[0].switches_per_min, 2.5);
  EXPECT_DOUBLE_EQ(m1.agents[0].overridden, 0.85);
  EXPECT_EQ(m1.agents[1].id, 4);
  EXPECT_EQ(r.matches[1].outcome, "draw");
  EXPECT_EQ(r.matches[1].late_commands, 5);
  ASSERT_EQ(r.matches[1].agents.size(), 1u);
  EXPECT_DOUBLE_EQ(r.matches[1].agents[0].switches_per_min, 3.0);
}

TEST(Results, ADamagedLogLineIsLeftOutAndNamedTheRestKept) {
  test::TempDir d;
  // A bridge killed while writing its second line; an agent's figures with a non-number.
  write(d.file("bridge.log"), kMatch1 + "match 2 seed 8 outcome OUTCOME_DRAW ticks 5");
  write(d.file("agent-01.log"), figures(1, 1, "red", 2.5) + "figures 1 id 2 team red decider fsm alive_s x\n");
  auto r = gather_results(manifest(), d.file("bridge.log"), {d.file("agent-01.log")});
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_EQ(r.matches[0].agents.size(), 1u);
  ASSERT_EQ(r.skipped.size(), 2u);
  EXPECT_NE(r.skipped[0].find("agent-01.log: figures line 2: field 'alive_s': 'x' is not a finite number"),
            std::string::npos)
      << r.skipped[0];
  EXPECT_NE(r.skipped[1].find("bridge.log: match line 2: no field 'sim_s'"), std::string::npos) << r.skipped[1];
}

TEST(Results, AMatchWithMostCommandsLateStalled) {
  test::TempDir d;
  // match 2: 5 of 3072 late (fine); match 3: 2873 of 3066 late (the forged-packet run of #17).
  write(d.file("bridge.log"), kMatch1 + kMatch2 +
                                  "match 3 seed 9 outcome OUTCOME_DRAW ticks 512 hash 00ef sim_s 51.2 red_alive 3 "
                                  "blue_alive 3 red_shots 0 blue_shots 0 late_ticks 500 commands_due 3066 "
                                  "late_commands 2873 deadline_missed 0 commands 193\n");
  const auto r = gather_results(manifest(), d.file("bridge.log"), {});
  const auto stalled = stalled_matches(r);
  ASSERT_EQ(stalled.size(), 1u);
  EXPECT_EQ(stalled[0], "match 3 stalled: 2873 of 3066 commands late (94%); its result is not a normal one");
}

TEST(Results, ALockstepMatchWithMostTicksOnTheTimeoutStalled) {
  test::TempDir d;
  // match 2: 3 of 512 ticks late (fine); match 3: 90 of 150 (agents that never answer).
  write(d.file("bridge.log"), kMatch1 + kMatch2 +
                                  "match 3 seed 9 outcome OUTCOME_DRAW ticks 150 hash 00ef sim_s 15 red_alive 3 "
                                  "blue_alive 3 red_shots 0 blue_shots 0 late_ticks 90 commands_due 0 "
                                  "late_commands 0 deadline_missed 0 commands 420\n");
  const auto r = gather_results(manifest(), d.file("bridge.log"), {});
  ASSERT_EQ(r.matches.size(), 3u);
  EXPECT_EQ(r.matches[1].late_ticks, 3);
  const auto stalled = stalled_matches(r);
  ASSERT_EQ(stalled.size(), 1u);
  EXPECT_EQ(stalled[0], "match 3 stalled: 90 of 150 lockstep ticks ran on the timeout (60%); its result is not a normal one");
}

TEST(Results, AMatchWhoseMedianCommandWaitedOutTheAgentsWaitStalled) {
  test::TempDir d;
  // The forged-packet run on the LAN: every tick answered in time for the bridge (1 s), but
  // the agents waited 300 ms for teammates' reports or P on most of them.
  write(d.file("bridge.log"), kMatch1 +
                                  "match 2 seed 8 outcome OUTCOME_DRAW ticks 200 hash 00cd sim_s 20.0 red_alive 2 "
                                  "blue_alive 3 red_shots 0 blue_shots 1 late_ticks 1 commands_due 0 late_commands 0 "
                                  "deadline_missed 189 commands 329 rtt_p50_ms 300.703 rtt_p99_ms 602.106\n");
  const auto r = gather_results(manifest(), d.file("bridge.log"), {});
  ASSERT_EQ(r.matches.size(), 2u);
  EXPECT_DOUBLE_EQ(r.matches[1].rtt_p50_ms, 300.703);
  const auto stalled = stalled_matches(r);
  ASSERT_EQ(stalled.size(), 1u);
  EXPECT_EQ(stalled[0], "match 2 stalled: its median command came 300.7 ms after the clock (the agents wait 300 ms for "
                        "a teammate's report or P before deciding without it); its result is not a normal one");
}

TEST(Results, FiguresOfAMatchTheBridgeDidNotPlayAreNamed) {
  test::TempDir d;
  write(d.file("bridge.log"), kMatch1 + kMatch2);
  // Agent 5 took forged clocks for new matches (the LAN forged-packet run).
  write(d.file("agent-05.log"), figures(1, 5, "blue", 2.0) + figures(13631489, 5, "blue", 0.0) + figures(2, 5, "blue", 1.0));
  const auto r = gather_results(manifest(), d.file("bridge.log"), {d.file("agent-05.log")});
  ASSERT_EQ(r.matches.size(), 2u);
  EXPECT_EQ(r.matches[0].agents.size(), 1u);
  ASSERT_EQ(r.foreign.size(), 1u);
  EXPECT_EQ(r.foreign[0], "agent 5 reported figures of match 13631489, which this run's bridge (matches 1 to 2) did not "
                          "play: a clock of another run on the domain, or forged");
  EXPECT_TRUE(gather_results(manifest(), d.file("bridge.log"), {}).foreign.empty());
}

TEST(Results, AMatchStoppedBeforeItsEndIsNamedNotSkipped) {
  test::TempDir d;
  write(d.file("bridge.log"), kMatch1 +
                                  "match 2 seed 8 outcome OUTCOME_NONE ticks 71 hash 00cd sim_s 7.1 red_alive 3 "
                                  "blue_alive 3 red_shots 0 blue_shots 0 late_ticks 71 commands_due 0 late_commands 0 "
                                  "deadline_missed 599 commands 49 rtt_p50_ms 301.792\n");
  const auto r = gather_results(manifest(), d.file("bridge.log"), {});
  ASSERT_EQ(r.matches.size(), 1u);
  EXPECT_TRUE(r.skipped.empty());
  ASSERT_EQ(r.unfinished.size(), 1u);
  EXPECT_EQ(r.unfinished[0], "match 2 did not finish: stopped at tick 71, 71 of its ticks on the lockstep timeout, "
                             "median command 301.8 ms after the clock");
}

TEST(Results, JsonReadsBackAsWritten) {
  test::TempDir d;
  write(d.file("bridge.log"), kMatch1 + kMatch2);
  write(d.file("agent-01.log"), figures(1, 1, "red", 2.5) + figures(2, 1, "red", 3.0));
  const auto r = gather_results(manifest(), d.file("bridge.log"), {d.file("agent-01.log")});
  write_results(d.file("results.json"), r);
  const auto back = read_results(d.file("results.json"));
  EXPECT_EQ(to_json(back), to_json(r));
  EXPECT_EQ(back.manifest.name, "3v3-pfsm");
  EXPECT_EQ(back.manifest.red.model, "deploy/models/pfsm-drl.pt");
  ASSERT_EQ(back.matches.size(), 2u);
  EXPECT_EQ(back.matches[1].outcome, "draw");
  EXPECT_DOUBLE_EQ(back.matches[1].agents[0].switches_per_min, 3.0);
}

TEST(Results, ADamagedFileIsRefusedNamingTheField) {
  test::TempDir d;
  write(d.file("bridge.log"), kMatch1);
  write(d.file("agent-01.log"), figures(1, 1, "red", 2.5));
  const auto good = to_json(gather_results(manifest(), d.file("bridge.log"), {d.file("agent-01.log")}));
  auto with = [&](const std::string& from, const std::string& to) {
    auto text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    write(d.file("bad.json"), text);
    return d.file("bad.json");
  };
  EXPECT_ERROR_HAS(read_results(with("\"red_win\"", "\"win\"")), "bad.json: matches[0].outcome: 'win' is not");
  EXPECT_ERROR_HAS(read_results(with("\"ticks\": 163", "\"ticks\": -1")), "bad.json: matches[0].ticks: out of range");
  EXPECT_ERROR_HAS(read_results(with("\"sim_s\": 16.3", "\"sim_s\": \"16.3\"")),
                   "bad.json: matches[0].sim_s: not a number");
  EXPECT_ERROR_HAS(read_results(with("\"team\": \"red\"", "\"side\": \"red\"")),
                   "bad.json: matches[0].agents[0].team: missing");
  EXPECT_ERROR_HAS(read_results(with("\"version\": 1", "\"version\": 2")), "bad.json: version: 2 (this build reads");
  write(d.file("cut.json"), good.substr(0, good.size() / 2));
  EXPECT_ERROR_HAS(read_results(d.file("cut.json")), "cut.json: not JSON");
  EXPECT_ERROR_HAS(read_results(d.file("none.json")), "none.json: cannot open");
  EXPECT_ERROR_HAS(write_results(d.file("no/such/dir/r.json"), {}), "cannot write");
}

}  // namespace
}  // namespace swarm::launch
