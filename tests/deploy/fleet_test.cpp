// Fleet files, the per-host profiles generated from them, and the DDS Security documents
// of a fleet: pure, no sockets.
#include <gtest/gtest.h>

#include "support/errors.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "swarm/launch/fleet.hpp"
#include "swarm/security/access.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/security.hpp"

namespace swarm::launch {
namespace {

using test::error_of;

const std::string kShipped = std::string(SWARM_SOURCE_DIR) + "/deploy/fleets/lan-3v3.yaml";
const std::string kHead = "name: f\nhosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge]}\n";

TEST(Fleet, ShippedFleetParses) {
  auto f = load_fleet(kShipped);
  EXPECT_EQ(f.hosts.size(), 8u);
  EXPECT_EQ(f.domain_id, 42);
  EXPECT_EQ(f.discovery, Fleet::Discovery::multicast);
  EXPECT_TRUE(f.security.empty());
  ASSERT_NE(f.host("red2"), nullptr);
  ASSERT_EQ(f.host("red2")->processes.size(), 1u);
  EXPECT_EQ(f.host("red2")->processes[0].id, 2);
  EXPECT_EQ(f.host("red2")->interface_name, "eth0");
  EXPECT_EQ(f.host("nope"), nullptr);
  // Red is PFSM-DRL: its command center runs on the base station.
  ASSERT_NE(center_host(f, "red"), nullptr);
  EXPECT_EQ(center_host(f, "red")->name, "base");
  EXPECT_EQ(center_host(f, "blue"), nullptr);
}

TEST(Fleet, ErrorsNameFileLineAndField) {
  EXPECT_ERROR_HAS(parse_fleet(kHead + "domian: 3\n", "f.yaml"), "f.yaml:4:1: field 'domian': unknown field (known: backend, domain, ");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "domain: 300\n", "f.yaml"), "f.yaml:4:9: field 'domain': 300 is out of range [0, 230]");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "backend: opendds\n", "f.yaml"), "f.yaml:4:10: field 'backend': expected fast or cyclone");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "network: {discovery: smoke}\n", "f.yaml"),
                   "f.yaml:4:22: field 'network.discovery': expected multicast, peers or server, got 'smoke'");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: r1, address: 10.0.0.300, run: [agent 1]}\n", "f.yaml"),
                   "f.yaml:4:25: field 'hosts[1].address': '10.0.0.300' is not an IPv4 address");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: sim, address: 10.0.0.3}\n", "f.yaml"), "host 'sim' is named twice");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: r1, address: 10.0.0.2}\n", "f.yaml"), "10.0.0.2 is used by two hosts");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: r1, address: 10.0.0.3, run: [agent 1, agent 1]}\n", "f.yaml"),
                   "f.yaml:4:50: field 'hosts[1].run[1]': agent 1 runs on two hosts");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: r1, address: 10.0.0.3, run: [agent]}\n", "f.yaml"),
                   "'agent N' needs a vehicle id N >= 1");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: r1, address: 10.0.0.3, run: [rocket]}\n", "f.yaml"),
                   "unknown process 'rocket' (bridge, record, monitor, view [PORT], center red|blue, agent N, perception CAMERA "
                   "[vehicle=N], rollout, train [RANK])");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [perception]}\n", "f.yaml"),
                   "f.yaml:4:40: field 'hosts[1].run[0]': 'perception CAMERA' needs a camera");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [perception topic threads=2]}\n", "f.yaml"),
                   "unexpected 'threads=2' after 'perception topic' (config=FILE, calibration=FILE or vehicle=N)");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [perception topic config=]}\n", "f.yaml"),
                   "'config=' needs a file");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [perception topic]}\n"
                                       "  - {name: c, address: 10.0.0.4, run: [perception /dev/video0]}\n", "f.yaml"),
                   "f.yaml:5:40: field 'hosts[2].run[0]': perception runs twice");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [center green]}\n", "f.yaml"),
                   "f.yaml:4:40: field 'hosts[1].run[0]': 'center T' needs a team, red or blue, got 'center green'");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [center red]}\n"
                                       "  - {name: c, address: 10.0.0.4, run: [center red]}\n", "f.yaml"),
                   "f.yaml:5:40: field 'hosts[2].run[0]': team red's command center runs twice");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: s2, address: 10.0.0.3, run: [bridge]}\n", "f.yaml"),
                   "a fleet runs exactly one bridge (or, a training fleet, none); this one has 2");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "partitions: {red: a, blue: a}\n", "f.yaml"), "two different, non-empty partitions");
  EXPECT_ERROR_HAS(parse_fleet("name: f\n", "f.yaml"), "f.yaml:1:1: field 'hosts': missing");
  EXPECT_ERROR_HAS(load_fleet("/nonexistent.yaml"), "fleet /nonexistent.yaml: cannot open the file");
}

TEST(Fleet, ATrainingFleetPlacesTheLearnersAndTheWorkers) {
  auto f = load_fleet(std::string(SWARM_SOURCE_DIR) + "/deploy/fleets/lan-train.yaml");
  EXPECT_TRUE(f.trains);
  EXPECT_EQ(f.training.config, data::find("train/ppo.yaml"));
  ASSERT_NE(f.host("base"), nullptr);
  EXPECT_EQ(f.host("base")->processes[0].kind, FleetProcess::Kind::train);
  EXPECT_EQ(f.host("w1")->processes[0].kind, FleetProcess::Kind::rollout);
  const std::string head = "name: t\nhosts:\n  - {name: base, address: 10.0.0.3, run: [train]}\n";
  EXPECT_EQ(parse_fleet(head + "  - {name: l2, address: 10.0.0.4, run: [train 1]}\n", "t.yaml").host("l2")->processes[0].rank, 1);
  EXPECT_ERROR_HAS(parse_fleet("name: t\nhosts:\n  - {name: w, address: 10.0.0.3, run: [rollout]}\n", "t.yaml"),
                   "t.yaml: 1 host(s) run 'rollout', but no host runs 'train'");
  EXPECT_ERROR_HAS(parse_fleet(head + "  - {name: l2, address: 10.0.0.4, run: [train 2]}\n", "t.yaml"),
                   "the learners' ranks must be 0 ('train', the lead) to K-1, one each; they are 0, 2");
  EXPECT_ERROR_HAS(parse_fleet(head + "  - {name: l2, address: 10.0.0.4, run: [train 0]}\n", "t.yaml"),
                   "field 'hosts[1].run[0]': learner rank 0 runs twice");
  EXPECT_ERROR_HAS(parse_fleet(head + "  - {name: l2, address: 10.0.0.4, run: [train x]}\n", "t.yaml"),
                   "'train RANK' needs a rank from 0 to 63, got 'train x'");
  // With DDS Security: the lead learner writes the model and the orders, the workers (one
  // identity) their heartbeats and trajectories; the other ranks need none (c10d).
  auto secure = parse_fleet(head + "  - {name: w, address: 10.0.0.5, run: [rollout, rollout]}\n"
                                   "  - {name: l2, address: 10.0.0.4, run: [train 1]}\nsecurity: /sec\n", "t.yaml");
  auto ps = security::participants(secure, 3);
  auto find = [&](const std::string& name) {
    return std::count_if(ps.begin(), ps.end(), [&](const auto& x) { return x.name == name; });
  };
  EXPECT_EQ(find("train"), 1);
  EXPECT_EQ(find("rollout"), 1);
  for (const auto& x : ps)
    if (x.name == "rollout") {
      ASSERT_EQ(x.publish.size(), 1u);
      EXPECT_EQ(x.publish[0].topics, (std::vector<std::string>{"swarm/train/worker", "swarm/train/trajectory"}));
    }
  EXPECT_ERROR_HAS(parse_fleet(kHead + "training: {config: train/ppo.yaml}\n", "t.yaml"),
                   "t.yaml: field 'training': no host runs 'train'");
  EXPECT_ERROR_HAS(parse_fleet(head + "training: {episodes: -1}\n", "t.yaml"), "field 'training.episodes'");
}

TEST(Fleet, OnboardPerceptionNamesItsVehicle) {
  auto f = parse_fleet(kHead + "  - {name: v1, address: 10.0.0.3, run: [perception topic vehicle=1, perception topic]}\n"
                               "  - {name: v2, address: 10.0.0.4, run: [perception /dev/video0 vehicle=2 config=c.yaml]}\n",
                       "f.yaml");
  ASSERT_NE(onboard_perception_host(f, 2), nullptr);
  EXPECT_EQ(onboard_perception_host(f, 2)->name, "v2");
  EXPECT_EQ(onboard_perception_host(f, 2)->processes.at(0).config, "c.yaml");
  EXPECT_EQ(onboard_perception_host(f, 3), nullptr);
  EXPECT_EQ(perception_host(f)->name, "v1");  // the fixed camera's, beside an onboard one
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [perception topic vehicle=x]}\n", "f.yaml"),
                   "'vehicle=' needs a vehicle id N >= 1, got 'x'");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [perception topic vehicle=0]}\n", "f.yaml"),
                   "'vehicle=' needs a vehicle id N >= 1, got '0'");
  EXPECT_ERROR_HAS(parse_fleet(kHead + "  - {name: b, address: 10.0.0.3, run: [perception topic vehicle=1]}\n"
                                       "  - {name: c, address: 10.0.0.4, run: [perception topic vehicle=1]}\n",
                               "f.yaml"),
                   "field 'hosts[2].run[0]': perception of vehicle 1's onboard camera runs twice");
}

TEST(Fleet, PerceptionTakesItsCameraConfigAndCalibration) {
  auto f = parse_fleet(kHead + "  - {name: base, address: 10.0.0.3, run: [record, perception /dev/video2 "
                               "config=cam.yaml calibration=cal.yaml]}\n",
                       "f.yaml");
  ASSERT_NE(perception_host(f), nullptr);
  EXPECT_EQ(perception_host(f)->name, "base");
  const auto& p = f.host("base")->processes.at(1);
  EXPECT_EQ(p.kind, FleetProcess::Kind::perception);
  EXPECT_EQ(p.camera, "/dev/video2");
  EXPECT_EQ(p.config, "cam.yaml");
  EXPECT_EQ(p.calibration, "cal.yaml");
  EXPECT_EQ(perception_host(parse_fleet(kHead, "f.yaml")), nullptr);
}

TEST(Fleet, HostProfilesRoundTrip) {
  auto f = load_fleet(kShipped);
  auto p = host_profile(f, *f.host("blue3"));
  EXPECT_EQ(p.kind, dds::NetworkProfile::Kind::lan);
  EXPECT_TRUE(p.multicast);
  EXPECT_TRUE(p.peers.empty());
  f.discovery = Fleet::Discovery::peers;
  p = host_profile(f, *f.host("blue3"));
  EXPECT_FALSE(p.multicast);
  ASSERT_EQ(p.peers.size(), 8u);  // every host, this one included
  EXPECT_EQ(p.peers[0], "10.42.0.2");
  auto back = dds::parse_profile(profile_yaml(p), "generated.yaml");
  EXPECT_EQ(back.interface_name, "eth0");
  EXPECT_EQ(back.peers, p.peers);
  EXPECT_EQ(back.multicast, p.multicast);
  EXPECT_EQ(back.max_participants_per_host, p.max_participants_per_host);
}

TEST(Fleet, DiscoveryServer) {
  const std::string head = "name: f\nbackend: fast\n";
  const std::string hosts = "hosts:\n  - {name: sim, address: 10.0.0.2, run: [bridge]}\n"
                            "  - {name: r1, address: 10.0.0.3, run: [agent 1]}\n";
  auto f = parse_fleet(head + "network: {discovery: server, server: sim}\n" + hosts, "f.yaml");
  EXPECT_EQ(f.discovery, Fleet::Discovery::server);
  EXPECT_EQ(f.server_host, "sim");
  auto p = host_profile(f, *f.host("r1"));
  EXPECT_FALSE(p.multicast);
  EXPECT_TRUE(p.peers.empty());
  EXPECT_EQ(p.discovery_server, "10.0.0.2");
  auto back = dds::parse_profile(profile_yaml(p), "generated.yaml");
  EXPECT_EQ(back.discovery_server, "10.0.0.2");
  EXPECT_EQ(back.discovery_server_port, 11811);
  EXPECT_ERROR_HAS(parse_fleet(head + "network: {discovery: server}\n" + hosts, "f.yaml"),
                   "f.yaml:3:22: field 'network.discovery': 'server' needs field 'network.server'");
  EXPECT_ERROR_HAS(parse_fleet(head + "network: {discovery: server, server: base}\n" + hosts, "f.yaml"),
                   "f.yaml:3:38: field 'network.server': no host named 'base' in 'hosts'");
  EXPECT_ERROR_HAS(parse_fleet("name: f\nnetwork: {discovery: server, server: sim}\n" + hosts, "f.yaml"),
                   "field 'network.discovery': 'server' is a Fast DDS option (this fleet's backend is cyclone)");
  EXPECT_ERROR_HAS(parse_fleet(head + "security: sec\nnetwork: {discovery: server, server: sim}\n" + hosts, "f.yaml"),
                   "f.yaml:3:11: field 'security': a secure fleet cannot use 'discovery: server'");
  EXPECT_ERROR_HAS(parse_fleet(head + "network: {discovery: peers, server: sim}\n" + hosts, "f.yaml"),
                   "field 'network.server': only with 'discovery: server'");
}

TEST(FleetSecurity, PermissionsFollowTheTeams) {
  auto f = load_fleet(kShipped);
  auto list = security::participants(f, 3);
  ASSERT_EQ(list.size(), 11u);  // bridge, record, monitor, 6 agents, 2 command centers
  auto find = [&](const std::string& n) -> const security::Participant& {
    for (const auto& p : list)
      if (p.name == n) return p;
    ADD_FAILURE() << n;
    return list[0];
  };
  const auto& red = find("agent-1");
  EXPECT_EQ(red.team, "red");
  for (const auto& r : red.publish) EXPECT_EQ(r.partitions, std::vector<std::string>{"red"});
  const auto& blue = find("agent-4");
  for (const auto& r : blue.publish) EXPECT_EQ(r.partitions, std::vector<std::string>{"blue"});
  auto xml = security::permissions_xml(blue, 42, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(xml.find("<subject_name>CN=agent-4,O=swarm</subject_name>"), std::string::npos);
  EXPECT_EQ(xml.find("<partition>red</partition>"), std::string::npos);  // blue never touches red
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
  // Only the bridge publishes poses and match status.
  for (const auto& p : list)
    for (const auto& r : p.publish)
      for (const auto& t : r.topics)
        if (t == "swarm/mocap/pose" || t == "swarm/world/status") {
          EXPECT_EQ(p.name, "bridge");
        }
  // An agent reads its own vehicle's poses and detections only (per-vehicle partitions).
  bool own_pose = false;
  for (const auto& r : blue.subscribe)
    for (const auto& t : r.topics)
      if (t == "swarm/mocap/pose") own_pose = r.partitions == std::vector<std::string>{"vehicle/4"};
  EXPECT_TRUE(own_pose);
  // A team's command center writes that team's P, and only there.
  const auto& center = find("center-red");
  ASSERT_EQ(center.publish.size(), 1u);
  EXPECT_EQ(center.publish[0].topics, std::vector<std::string>{"swarm/decision/transition"});
  EXPECT_EQ(center.publish[0].partitions, std::vector<std::string>{"red"});
  auto gov = security::governance_xml(42);
  EXPECT_NE(gov.find("<allow_unauthenticated_participants>false"), std::string::npos);
  EXPECT_NE(gov.find("<data_protection_kind>ENCRYPT"), std::string::npos);
  EXPECT_NE(gov.find("<discovery_protection_kind>ENCRYPT"), std::string::npos);
}

TEST(FleetSecurity, PerceptionPublishesOnlyCameraPoses) {
  auto f = parse_fleet(kHead + "  - {name: base, address: 10.0.0.3, run: [perception topic]}\n", "f.yaml");
  const security::Participant* perception = nullptr;
  auto list = security::participants(f, 3);
  for (const auto& p : list)
    if (p.name == "perception") perception = &p;
  ASSERT_NE(perception, nullptr);
  ASSERT_EQ(perception->publish.size(), 1u);
  EXPECT_EQ(perception->publish[0].topics, std::vector<std::string>{"swarm/perception/pose"});
  EXPECT_EQ(perception->publish[0].partitions, std::vector<std::string>{"vehicle/*"});  // every vehicle's
  ASSERT_EQ(perception->subscribe.size(), 1u);
  EXPECT_EQ(perception->subscribe[0].topics, std::vector<std::string>{"swarm/camera/image"});
  // Nobody else publishes camera poses.
  for (const auto& p : list)
    for (const auto& r : p.publish)
      for (const auto& t : r.topics)
        if (t == "swarm/perception/pose") {
          EXPECT_EQ(p.name, "perception");
        }
}

TEST(FleetSecurity, TheViewReadsEverythingAndWritesNothing) {
  auto f = parse_fleet(kHead + "  - {name: base, address: 10.0.0.3, run: [view 9000]}\n", "f.yaml");
  auto list = security::participants(f, 3);
  const security::Participant* view = nullptr;
  for (const auto& p : list) {
    if (p.name == "view") view = &p;
    EXPECT_NE(p.name, "agent-9000");  // the view's port is not read as an agent's id
  }
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->publish.empty());
  ASSERT_EQ(view->subscribe.size(), 1u);
  EXPECT_EQ(view->subscribe[0].topics, std::vector<std::string>{"*"});
  EXPECT_EQ(view->subscribe[0].partitions, (std::vector<std::string>{"", "red", "blue", "vehicle/*"}));
  const auto xml = security::permissions_xml(*view, 42, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  EXPECT_NE(xml.find("<subject_name>CN=view,O=swarm</subject_name>"), std::string::npos);
  EXPECT_EQ(xml.find("<publish>"), std::string::npos);
  EXPECT_NE(xml.find("<subscribe>"), std::string::npos);
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
}

TEST(FleetSecurity, OnboardPerceptionPublishesOnlyItsVehiclesPose) {
  auto f = parse_fleet(kHead + "  - {name: v2, address: 10.0.0.3, run: [agent 2, perception topic vehicle=2]}\n", "f.yaml");
  auto list = security::participants(f, 3);
  auto it = std::find_if(list.begin(), list.end(), [](const auto& p) { return p.name == "perception-2"; });
  ASSERT_NE(it, list.end());
  ASSERT_EQ(it->publish.size(), 1u);
  EXPECT_EQ(it->publish[0].topics, std::vector<std::string>{"swarm/perception/pose"});
  EXPECT_EQ(it->publish[0].partitions, std::vector<std::string>{"vehicle/2"});
  EXPECT_EQ(it->subscribe[0].topics, std::vector<std::string>{"swarm/camera/image"});
}

TEST(FleetSecurity, MissingFilesAreNamed) {
  EXPECT_ERROR_HAS(dds::load_security("/nonexistent-folder"), "not a folder");
  auto dir = std::filesystem::temp_directory_path() / ("swarm-sec-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  EXPECT_ERROR_HAS(dds::load_security(dir.string()), "identity_ca.pem is missing");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace swarm::launch
