// The launch plan (swarm/launch/plan.hpp) of the shipped manifests and of each host of the
// shipped fleet, and the flag overrides: what `swarm launch` would start, without starting it.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#include "support/errors.hpp"
#include "support/temp_files.hpp"
#include "swarm/core/data.hpp"
#include "swarm/launch/plan.hpp"

namespace swarm::launch {
namespace {

using Args = std::vector<std::string>;

const std::string kSource = SWARM_SOURCE_DIR;
const std::string kBin = "/opt/swarm/bin";
const std::string kRun = "runs/r";

Manifest manifest(const std::string& relative) { return load_manifest(kSource + "/" + relative); }
// A fleet's manifest: the shipped fleet's is found in the build tree's data folder (absolute),
// a fleet text's "deploy/manifests/..." nowhere from the tests' folder (relative to the source).
std::string source_path(const std::string& p) { return p.starts_with('/') ? p : kSource + "/" + p; }

PlanOptions options() {
  PlanOptions o;
  o.run_dir = kRun;
  o.bin_dir = kBin;
  return o;
}

Plan plan_of(const Manifest& m, PlanOptions o = options()) { return make_plan(m, nullptr, nullptr, o); }

std::vector<std::string> names(const Plan& p) {
  std::vector<std::string> out;
  for (const auto& q : p.processes) out.push_back(q.name);
  return out;
}

const Process& find(const Plan& p, const std::string& name) {
  for (const auto& q : p.processes)
    if (q.name == name) return q;
  throw std::runtime_error("no process " + name);
}

// The value after `flag` in `args`, or "(none)".
std::string flag(const Process& p, const std::string& name) {
  auto it = std::find(p.argv.begin(), p.argv.end(), name);
  return it == p.argv.end() ? "(none)" : std::next(it) == p.argv.end() ? "" : *std::next(it);
}
bool has(const Process& p, const std::string& name) {
  return std::find(p.argv.begin(), p.argv.end(), name) != p.argv.end();
}

TEST(Plan, Manifest3v3RunsOneAgentPerVehicleThenTheBridge) {
  auto p = plan_of(manifest("deploy/manifests/3v3.yaml"));
  EXPECT_EQ(names(p), (Args{"agent-01", "agent-02", "agent-03", "agent-04", "agent-05", "agent-06", "bridge"}));
  EXPECT_TRUE(p.has_bridge);
  EXPECT_TRUE(p.files.empty());  // loopback: no profile to write
  EXPECT_EQ(p.domain, 0);
  EXPECT_EQ(p.manifest.name, "3v3");
  for (const auto& q : p.processes) {
    EXPECT_EQ(q.essential, q.name == "bridge") << q.name;
    EXPECT_EQ(q.log, kRun + "/" + q.name + ".log");
    EXPECT_TRUE(q.env.empty()) << q.name;
  }
  EXPECT_EQ(find(p, "agent-01").argv,
            (Args{kBin + "/swarm-agent", "--id", "1", "--team", "red", "--decider", "fsm", "--decision-period", "0.2",
                  "--backend", "cyclone", "--domain", "0", "--scenario", data::find("scenarios/paper-3v3.yaml"),
                  "--team-size", "3", "--log-level", "info"}));
  for (int i = 1; i <= 6; ++i) {
    const auto& a = find(p, "agent-0" + std::to_string(i));
    EXPECT_EQ(flag(a, "--id"), std::to_string(i));
    EXPECT_EQ(flag(a, "--team"), i <= 3 ? "red" : "blue");
    EXPECT_EQ(flag(a, "--decider"), i <= 3 ? "fsm" : "ifelse");
    EXPECT_FALSE(has(a, "--wait-center"));
    EXPECT_FALSE(has(a, "--network"));
  }
  EXPECT_EQ(find(p, "bridge").argv,
            (Args{kBin + "/swarm-bridge", "--matches", "3", "--seed", "1", "--decision-period", "0.2", "--lockstep",
                  "--backend", "cyclone", "--domain", "0", "--scenario", data::find("scenarios/paper-3v3.yaml"),
                  "--team-size", "3", "--log-level", "info"}));
}

TEST(Plan, PfsmManifestStartsTheRedCommandCenterFirst) {
  auto p = plan_of(manifest("deploy/manifests/3v3-pfsm.yaml"));
  ASSERT_EQ(p.processes.size(), 8u);
  EXPECT_EQ(p.processes.front().name, "center-red");
  EXPECT_EQ(p.processes.back().name, "bridge");
  EXPECT_EQ(p.processes.front().argv,
            (Args{kBin + "/swarm-center", "--team", "red", "--model", data::find("models/pfsm-drl.pt"), "--backend",
                  "cyclone", "--domain", "0", "--log-level", "info"}));
  EXPECT_FALSE(p.processes.front().essential);
  for (int i = 1; i <= 6; ++i) {
    const auto& a = find(p, "agent-0" + std::to_string(i));
    EXPECT_EQ(flag(a, "--decider"), i <= 3 ? "pfsm-drl" : "fsm");
    EXPECT_EQ(flag(a, "--wait-center"), i <= 3 ? "20" : "(none)");  // P comes from the red center
  }
}

TEST(Plan, RecordRunsTheRecorderIntoTheRunFolderBeforeTheBridge) {
  auto m = manifest("deploy/manifests/3v3-pfsm.yaml");
  EXPECT_EQ(names(plan_of(m)).size(), 8u);  // the manifest says record: false
  Overrides o;
  o.record = true;
  apply_overrides(m, o);
  auto p = plan_of(m);
  ASSERT_EQ(p.processes.size(), 9u);
  EXPECT_EQ(p.processes[7].name, "record");
  EXPECT_EQ(p.processes[7].argv,
            (Args{kBin + "/swarm-record", "-a", "-o", kRun + "/match.mcap", "--backend", "cyclone", "--domain", "0"}));
  EXPECT_EQ(p.processes[8].name, "bridge");
}

TEST(Plan, TheTeamRelayRunsBeforeTheAgentsThatReadIt) {
  auto m = manifest("deploy/manifests/3v3.yaml");
  EXPECT_FALSE(m.team_relay);
  for (const auto& q : plan_of(m).processes) EXPECT_FALSE(has(q, "--team-relay")) << q.name;
  Overrides o;
  o.team_relay = true;
  apply_overrides(m, o);
  auto p = plan_of(m);
  ASSERT_EQ(p.processes.size(), 8u);
  EXPECT_EQ(p.processes[0].name, "relay");
  EXPECT_TRUE(p.processes[0].essential);  // no relay, no teammates' states: the run ends
  EXPECT_EQ(p.processes[0].argv,
            (Args{kBin + "/swarm-relay", "--backend", "cyclone", "--domain", "0", "--log-level", "info"}));
  for (int i = 1; i <= 6; ++i) EXPECT_TRUE(has(p.processes[static_cast<std::size_t>(i)], "--team-relay")) << i;
  swarm::test::TempDir d;
  std::ofstream(d.file("m.yaml")) << "name: x\nteam_relay: true\n";
  EXPECT_TRUE(load_manifest(d.file("m.yaml")).team_relay);
  std::ofstream(d.file("bad.yaml")) << "name: x\nteam_relay: sometimes\n";
  EXPECT_ERROR_HAS(load_manifest(d.file("bad.yaml")), "field 'team_relay'");
}

TEST(Plan, TheShmProfileReachesEveryProcess) {
  auto m = manifest("deploy/manifests/3v3-pfsm.yaml");
  EXPECT_EQ(m.network, "loopback");
  for (const auto& q : plan_of(m).processes) EXPECT_EQ(flag(q, "--network"), "(none)") << q.name;
  Overrides o;
  o.network = "shm";
  apply_overrides(m, o);
  auto p = plan_of(m);
  ASSERT_FALSE(p.processes.empty());
  for (const auto& q : p.processes) EXPECT_EQ(flag(q, "--network"), "shm") << q.name;
  swarm::test::TempDir d;
  std::ofstream(d.file("m.yaml")) << "name: x\nnetwork: ethernet\n";
  EXPECT_ERROR_HAS(load_manifest(d.file("m.yaml")), "field 'network'");
}

TEST(Plan, ViewRunsSwarmViewOnItsPortBeforeTheBridge) {
  auto m = manifest("deploy/manifests/3v3.yaml");
  Overrides o;
  o.view_port = 9000;
  apply_overrides(m, o);
  auto p = plan_of(m);
  ASSERT_EQ(names(p).size(), 8u);
  EXPECT_EQ(p.processes[6].name, "view");
  EXPECT_FALSE(p.processes[6].essential);
  EXPECT_EQ(p.processes[6].argv, (Args{kBin + "/swarm-view", "--port", "9000", "--scenario", data::find("scenarios/paper-3v3.yaml"),
                                       "--backend", "cyclone", "--domain", "0", "--log-level", "info"}));
  EXPECT_EQ(p.processes[7].name, "bridge");
}

TEST(Plan, OverridesChangeOnlyWhatTheyName) {
  auto m = manifest("deploy/manifests/3v3.yaml");
  auto same = m;
  apply_overrides(same, {});
  EXPECT_EQ(same.matches, m.matches);
  EXPECT_EQ(same.team_size, m.team_size);
  EXPECT_EQ(same.seed, m.seed);
  EXPECT_EQ(same.lockstep, m.lockstep);
  EXPECT_EQ(same.record, m.record);

  Overrides o;
  o.matches = 5;
  o.team_size = 2;
  o.scenario = "s.yaml";
  o.decision_period_s = 0.5;
  o.seed = 7;
  o.realtime = true;
  o.speed = 3;
  apply_overrides(m, o);
  EXPECT_EQ(m.matches, 5);
  EXPECT_EQ(m.team_size, 2);
  EXPECT_EQ(m.scenario, "s.yaml");
  EXPECT_EQ(m.decision_period_s, 0.5);
  EXPECT_EQ(m.seed, 7u);
  EXPECT_FALSE(m.lockstep);
  EXPECT_EQ(m.speed, 3.0);
  EXPECT_EQ(m.red.decider, "fsm");  // not a flag

  auto opts = options();
  opts.domain = 9;
  opts.max_steps = 99;
  opts.log_level = "warn";
  auto p = plan_of(m, opts);
  EXPECT_EQ(names(p), (Args{"agent-01", "agent-02", "agent-03", "agent-04", "bridge"}));
  EXPECT_EQ(flag(find(p, "agent-03"), "--team"), "blue");
  EXPECT_EQ(find(p, "bridge").argv,
            (Args{kBin + "/swarm-bridge", "--matches", "5", "--seed", "7", "--decision-period", "0.5", "--speed", "3",
                  "--start-together", "--backend", "cyclone", "--domain", "9", "--scenario", "s.yaml", "--team-size",
                  "2", "--log-level", "warn", "--max-steps", "99"}));
}

TEST(Plan, PerceptionRunsOnTheCameraTopic) {
  auto p = plan_of(manifest("deploy/manifests/3v3-dropout.yaml"));
  ASSERT_GE(p.processes.size(), 2u);
  const auto& q = p.processes[p.processes.size() - 2];
  EXPECT_EQ(q.name, "perception");
  EXPECT_EQ(Args(q.argv.begin(), q.argv.begin() + 3), (Args{kBin + "/swarm-perception", "--camera", "topic"}));
}

TEST(Plan, OnboardPerceptionRunsOnePerVehicle) {
  auto m = manifest("deploy/manifests/3v3-onboard.yaml");
  EXPECT_EQ(m.onboard_perception, (std::vector<int>{1, 2, 3, 4, 5, 6}));
  auto p = plan_of(m);
  const auto& q = find(p, "perception-02");
  EXPECT_EQ(Args(q.argv.begin(), q.argv.begin() + 3), (Args{kBin + "/swarm-perception", "--vehicle", "2"}));
  EXPECT_EQ(p.processes.back().name, "bridge");  // they start before it
  Overrides o;
  o.team_size = 2;
  apply_overrides(m, o);
  EXPECT_ERROR_HAS(plan_of(m), "onboard_perception lists vehicle 5, but a 2v2 match has vehicles 1 to 4");
  swarm::test::TempDir d;
  for (auto [text, error] :
       {std::pair{"onboard_perception: [1, 1]\n", "m.yaml:1:25: field 'onboard_perception[1]': vehicle 1 is listed twice"},
        std::pair{"onboard_perception: [0]\n", "field 'onboard_perception[0]'"},
        std::pair{"onboard_perception: 3\n", "field 'onboard_perception'"}}) {
    std::ofstream(d.file("m.yaml")) << text;
    EXPECT_ERROR_HAS(load_manifest(d.file("m.yaml")), error);
  }
}

// The shipped fleet: red pfsm-drl with its center on the base station, one host per vehicle.
class FleetPlan : public ::testing::Test {
 protected:
  Fleet fleet = load_fleet(kSource + "/deploy/fleets/lan-3v3.yaml");
  Manifest m = load_manifest(source_path(fleet.manifest));

  Plan host(const std::string& name, PlanOptions o = options()) {
    const auto* h = fleet.host(name);
    if (!h) throw std::runtime_error("no host " + name);
    return make_plan(m, &fleet, h, o);
  }
};

TEST_F(FleetPlan, EachHostRunsItsShare) {
  EXPECT_EQ(names(host("sim")), (Args{"bridge"}));
  EXPECT_EQ(names(host("base")), (Args{"center-red", "record", "alive"}));
  EXPECT_EQ(names(host("red1")), (Args{"agent-01"}));
  EXPECT_EQ(names(host("red3")), (Args{"agent-03"}));
  EXPECT_EQ(names(host("blue1")), (Args{"agent-04"}));
  EXPECT_EQ(names(host("blue3")), (Args{"agent-06"}));
  EXPECT_TRUE(host("sim").has_bridge);
  EXPECT_FALSE(host("base").has_bridge);
  EXPECT_FALSE(host("red1").has_bridge);
  auto p = host("red2");
  EXPECT_EQ(p.manifest.name, "lan-3v3-red2");
  EXPECT_EQ(p.domain, 42);
}

TEST_F(FleetPlan, EveryProcessGetsTheHostsProfile) {
  for (const auto& h : fleet.hosts) {
    auto p = host(h.name);
    ASSERT_EQ(p.files.size(), 1u) << h.name;
    EXPECT_EQ(p.files[0].path, kRun + "/network.yaml");
    EXPECT_EQ(p.files[0].text, profile_yaml(host_profile(fleet, h)));
    EXPECT_NE(p.files[0].text.find("discovery: multicast"), std::string::npos);
    for (const auto& q : p.processes) {
      EXPECT_EQ(flag(q, "--network"), kRun + "/network.yaml") << q.name;
      EXPECT_EQ(flag(q, "--domain"), "42") << q.name;
      EXPECT_FALSE(has(q, "--security")) << q.name;  // the shipped fleet says security: none
    }
  }
}

TEST_F(FleetPlan, ProcessesOnTheLanNameTheirPartitions) {
  EXPECT_EQ(host("red1").processes[0].argv,
            (Args{kBin + "/swarm-agent", "--id", "1", "--team", "red", "--decider", "pfsm-drl", "--decision-period",
                  "0.2", "--partition", "red", "--wait-center", "20", "--backend", "cyclone", "--domain", "42",
                  "--scenario", data::find("scenarios/paper-3v3.yaml"), "--team-size", "3", "--log-level", "info",
                  "--network", kRun + "/network.yaml"}));
  EXPECT_EQ(flag(host("blue2").processes[0], "--partition"), "blue");
  auto base = host("base");
  EXPECT_EQ(base.processes[0].argv,
            (Args{kBin + "/swarm-center", "--team", "red", "--model", data::find("models/pfsm-drl.pt"), "--backend",
                  "cyclone", "--domain", "42", "--log-level", "info", "--partition", "red", "--network",
                  kRun + "/network.yaml"}));
  EXPECT_EQ(base.processes[2].argv,
            (Args{kBin + "/swarm-alive", "--period", "1", "--red-partition", "red", "--blue-partition", "blue",
                  "--backend", "cyclone", "--domain", "42", "--network", kRun + "/network.yaml"}));
  const Plan sim = host("sim");  // (a reference into a temporary plan dangled: found by the asan preset)
  const auto& bridge = sim.processes[0];
  EXPECT_TRUE(bridge.essential);
  EXPECT_EQ(flag(bridge, "--red-partition"), "red");
  EXPECT_EQ(flag(bridge, "--start-timeout"), "30");  // the hosts boot when they boot
}

TEST_F(FleetPlan, DomainFlagOverridesTheFleets) {
  auto o = options();
  o.domain = 0;
  auto p = host("red1", o);
  EXPECT_EQ(p.domain, 0);
  EXPECT_EQ(flag(p.processes[0], "--domain"), "0");
}

TEST_F(FleetPlan, DisagreementsWithTheManifestAreRefused) {
  Overrides o;
  o.team_size = 2;
  auto small = m;
  apply_overrides(small, o);
  EXPECT_ERROR_HAS(make_plan(small, &fleet, fleet.host("blue3"), options()),
                   "lan-3v3.yaml: host blue3 runs agent 6, but manifest " + data::find("manifests/3v3-pfsm.yaml") + " has 4 vehicles");
  auto no_model = manifest("deploy/manifests/3v3.yaml");
  EXPECT_ERROR_HAS(make_plan(no_model, &fleet, fleet.host("red1"), options()),
                   "host base runs 'center red', but manifest " + data::find("manifests/3v3-pfsm.yaml") + " gives team red no model");
  auto camera = manifest("deploy/manifests/3v3-dropout.yaml");
  EXPECT_ERROR_HAS(make_plan(camera, &fleet, fleet.host("sim"), options()),
                   "runs the perception process: place it on a host ('perception topic' in its run list");
  EXPECT_ERROR_HAS(make_plan(manifest("deploy/manifests/3v3-onboard.yaml"), &fleet, fleet.host("sim"), options()),
                   "runs perception on vehicle 1's onboard camera: place it on a host ('perception topic vehicle=1' in its run list)");
  auto relayed = m;
  relayed.team_relay = true;
  EXPECT_ERROR_HAS(make_plan(relayed, &fleet, fleet.host("sim"), options()), "team_relay (the manifest's, or --team-relay) is for one host");
}

TEST(FleetPlanText, TheViewRunsOnTheBaseStationOnItsLanAddress) {
  const std::string text =
      "name: f\nmanifest: deploy/manifests/3v3.yaml\n"
      "hosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge]}\n"
      "  - {name: base, address: 10.0.0.3, run: [record, view 9001]}\n";
  auto f = parse_fleet(text, "f.yaml");
  auto m = load_manifest(source_path(f.manifest));
  auto base = make_plan(m, &f, f.host("base"), options());
  EXPECT_EQ(names(base), (Args{"record", "view"}));
  EXPECT_EQ(flag(base.processes[1], "--port"), "9001");
  EXPECT_EQ(flag(base.processes[1], "--address"), "10.0.0.3");
  EXPECT_TRUE(has(base.processes[1], "--network"));
  EXPECT_ERROR_HAS(parse_fleet("name: f\nmanifest: m.yaml\nhosts:\n  - {name: b, address: 10.0.0.3, run: [view x]}\n", "g.yaml"),
                   "'view PORT' needs a TCP port from 1 to 65535, got 'view x'");
  // In a secure fleet it has a participant folder of its own (read-only permissions: access_test).
  auto secure = parse_fleet(text + "security: /sec\n", "s.yaml");
  EXPECT_EQ(flag(make_plan(m, &secure, secure.host("base"), options()).processes[1], "--security"), "/sec/view");
}

TEST(FleetPlanText, ATrainingFleetRunsTheLeadWithEveryWorkerAndTheOtherRanks) {
  const std::string text =
      "name: t\nbackend: fast\ndomain: 9\nnetwork: {interface: eth0}\ntraining: {config: train/ppo.yaml, episodes: 3}\n"
      "hosts:\n  - {name: base, address: 10.0.0.3, run: [train]}\n"
      "  - {name: l2, address: 10.0.0.4, run: [train 1]}\n"
      "  - {name: w1, address: 10.0.0.11, run: [rollout, rollout]}\n"
      "  - {name: w2, address: 10.0.0.12, run: [rollout]}\n";
  auto f = parse_fleet(text, "t.yaml");
  auto m = load_manifest(source_path(f.manifest));
  auto base = make_plan(m, &f, f.host("base"), options());
  ASSERT_EQ(names(base), (Args{"train"}));
  const auto& lead = base.processes[0];
  EXPECT_TRUE(lead.essential);
  EXPECT_EQ(flag(lead, "--workers"), "3");
  EXPECT_EQ(flag(lead, "--learners"), "2");
  EXPECT_EQ(flag(lead, "--rank"), "0");
  EXPECT_EQ(flag(lead, "--store"), "10.0.0.3:29500");
  EXPECT_EQ(flag(lead, "--learner-interface"), "eth0");
  EXPECT_EQ(flag(lead, "--episodes"), "3");
  EXPECT_EQ(flag(lead, "--backend"), "fast");
  EXPECT_EQ(flag(lead, "--domain"), "9");
  EXPECT_TRUE(has(lead, "--resume"));
  EXPECT_TRUE(has(lead, "--network"));
  auto other = make_plan(m, &f, f.host("l2"), options());
  ASSERT_EQ(names(other), (Args{"train-1"}));
  EXPECT_EQ(flag(other.processes[0], "--rank"), "1");
  EXPECT_EQ(flag(other.processes[0], "--store"), "10.0.0.3:29500");
  EXPECT_FALSE(has(other.processes[0], "--workers"));
  auto w1 = make_plan(m, &f, f.host("w1"), options());
  ASSERT_EQ(names(w1), (Args{"rollout", "rollout-2"}));
  EXPECT_EQ(flag(w1.processes[1], "--name"), "w1/rollout-2");
  EXPECT_TRUE(has(w1.processes[0], "--exit-with-learner"));
  EXPECT_EQ(flag(w1.processes[0], "--config"), data::find("train/ppo.yaml"));
  EXPECT_FALSE(w1.has_bridge);
}

TEST(FleetPlanText, PerceptionRunsWhereTheFleetPlacesIt) {
  const std::string text =
      "name: f\nmanifest: deploy/manifests/3v3-dropout.yaml\nsecurity: /sec\n"
      "hosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge]}\n"
      "  - {name: base, address: 10.0.0.3, run: [record, perception topic config=cam.yaml calibration=cal.yaml]}\n"
      "  - {name: r1, address: 10.0.0.4, run: [agent 1]}\n";
  auto f = parse_fleet(text, "f.yaml");
  auto m = load_manifest(source_path(f.manifest));
  auto base = make_plan(m, &f, f.host("base"), options());
  EXPECT_EQ(names(base), (Args{"record", "perception"}));
  EXPECT_EQ(base.processes[1].argv,
            (Args{kBin + "/swarm-perception", "--camera", "topic", "--config", "cam.yaml", "--calibration", "cal.yaml",
                  "--backend", "cyclone", "--domain", "0", "--scenario", data::find("scenarios/dropout-3v3.yaml"),
                  "--team-size", "3", "--log-level", "info", "--network", kRun + "/network.yaml", "--security",
                  "/sec/perception"}));
  // Nowhere else: not on the sim host, although the manifest asks for perception.
  EXPECT_EQ(names(make_plan(m, &f, f.host("sim"), options())), (Args{"bridge"}));
  EXPECT_EQ(names(make_plan(m, &f, f.host("r1"), options())), (Args{"agent-01"}));
}

TEST(FleetPlanText, OnboardPerceptionRunsWhereTheFleetPlacesIt) {
  std::string hosts = "hosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge]}\n";
  for (int v = 1; v <= 6; ++v)
    hosts += fmt::format("  - {{name: v{}, address: 10.0.0.{}, run: [agent {}, perception topic vehicle={}]}}\n", v, 2 + v, v, v);
  const std::string head = "name: f\nmanifest: deploy/manifests/3v3-onboard.yaml\nsecurity: /sec\n";
  auto f = parse_fleet(head + hosts, "f.yaml");
  auto m = load_manifest(source_path(f.manifest));
  auto v2 = make_plan(m, &f, f.host("v2"), options());
  EXPECT_EQ(names(v2), (Args{"agent-02", "perception-02"}));
  const auto& argv = v2.processes[1].argv;
  EXPECT_EQ(Args(argv.begin(), argv.begin() + 5), (Args{kBin + "/swarm-perception", "--camera", "topic", "--vehicle", "2"}));
  EXPECT_EQ(argv.back(), "/sec/perception-2");  // its own identity: it may write vehicle 2's pose only
  // The manifest's list and the fleet's places must agree.
  auto fewer = m;
  fewer.onboard_perception = {1, 2, 3};
  EXPECT_ERROR_HAS(make_plan(fewer, &f, f.host("v2"), options()),
                   "host v4 runs perception on vehicle 4's onboard camera, but manifest deploy/manifests/3v3-onboard.yaml "
                   "does not list it in onboard_perception");
  auto missing = parse_fleet(head + "hosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge, perception topic vehicle=1]}\n",
                             "f.yaml");
  EXPECT_ERROR_HAS(make_plan(m, &missing, missing.host("sim"), options()),
                   "runs perception on vehicle 2's onboard camera: place it on a host ('perception topic vehicle=2'");
}

TEST(FleetPlanText, DiscoveryServerFirstAndSecureParticipants) {
  const std::string text =
      "name: f\nmanifest: deploy/manifests/3v3.yaml\nbackend: fast\n"
      "network: {discovery: server, server: base}\n"
      "hosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge]}\n"
      "  - {name: base, address: 10.0.0.3, run: [record, agent 1]}\n";
  auto f = parse_fleet(text, "f.yaml");
  auto m = load_manifest(source_path(f.manifest));
  auto p = make_plan(m, &f, f.host("base"), options());
  EXPECT_EQ(names(p), (Args{"discovery-server", "agent-01", "record"}));
  EXPECT_EQ(p.processes[0].argv, (Args{kBin + "/swarm-discovery-server", "--backend", "fast", "--domain", "0",
                                       "--log-level", "info", "--network", kRun + "/network.yaml"}));
  EXPECT_EQ(p.manifest.backend, "fast");  // the fleet's vendor, not the manifest's
  EXPECT_NE(p.files[0].text.find("server: 10.0.0.3"), std::string::npos);
  EXPECT_EQ(names(make_plan(m, &f, f.host("sim"), options())), (Args{"bridge"}));

  auto secure = parse_fleet(
      "name: f\nmanifest: deploy/manifests/3v3.yaml\nsecurity: /sec\n"
      "hosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge, agent 2, monitor]}\n",
      "s.yaml");
  auto s = make_plan(m, &secure, secure.host("sim"), options());
  EXPECT_EQ(names(s), (Args{"agent-02", "alive", "bridge"}));
  EXPECT_EQ(flag(s.processes[0], "--security"), "/sec/agent-2");
  EXPECT_EQ(flag(s.processes[1], "--security"), "/sec/monitor");
  EXPECT_EQ(s.processes[2].argv.back(), "/sec/bridge");
}

TEST(Plan, CommandLinePutsTheEnvironmentFirst) {
  Process p{"x", {"/bin/swarm-x", "--a", "1"}, {{"K", "v"}, {"L", "w"}}, "x.log", false};
  EXPECT_EQ(command_line(p), "K=v L=w /bin/swarm-x --a 1");
  p.env.clear();
  EXPECT_EQ(command_line(p), "/bin/swarm-x --a 1");
}

TEST(Plan, AFleetNeedsItsHost) {
  Fleet f;
  EXPECT_ERROR_HAS(make_plan(Manifest{}, &f, nullptr, options()), "a fleet needs the host");
}

}  // namespace
}  // namespace swarm::launch
