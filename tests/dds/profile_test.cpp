// Network profiles and participant set-up: the loopback default, and every way a bad
// profile, domain, backend or environment is refused with a message that says where.
#include <gtest/gtest.h>

#include "support/errors.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/dds_helpers.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/network_profile.hpp"
#include "swarm/msg/sensing.hpp"

namespace swarm::dds {
namespace {

using test::error_of;

TEST(NetworkProfile, DefaultIsLoopbackOnly) {
  ParticipantOptions o;
  EXPECT_EQ(o.network.kind, NetworkProfile::Kind::loopback);
  EXPECT_EQ(o.network.name, "loopback");
  EXPECT_GE(o.network.max_participants_per_host, 128);
  EXPECT_NO_THROW(validate(o.network));
}

TEST(NetworkProfile, VendorDefaultIsRefused) {
  EXPECT_ERROR_HAS(load_profile("vendor-default"), "refused: a vendor's default configuration multicasts");
  EXPECT_ERROR_HAS(load_profile(""), "empty name");
}

TEST(NetworkProfile, UnknownNameListsWhereItLooked) {
  EXPECT_ERROR_HAS(load_profile("nope", {"/a", "/b"}), "unknown network profile 'nope' (looked for nope.yaml in: /a, /b)");
}

TEST(NetworkProfile, ErrorsNameFileLineAndField) {
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: eth0\ndiscovery: smoke\n", "x.yaml"),
                   "x.yaml:3:12: field 'discovery': expected multicast, peers or server, got 'smoke'");
  EXPECT_ERROR_HAS(parse_profile("kind: wan\n", "x.yaml"), "x.yaml:1:7: field 'kind': expected loopback or lan");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterfase: eth0\n", "x.yaml"), "x.yaml:2:1: field 'interfase': unknown field (known: discovery, interface, kind, max_participants_per_host, name, peers, server, server_port, shared_memory)");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: eth0\npeers: [10.0.0.1, 10.0.0.300]\n", "x.yaml"),
                   "x.yaml:3:19: field 'peers[1]': '10.0.0.300' is not an IPv4 address");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\n", "x.yaml"), "x.yaml: a lan profile needs field 'interface'");
  EXPECT_ERROR_HAS(parse_profile("name: x\n", "x.yaml"), "x.yaml:1:1: field 'kind': missing (loopback or lan)");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: [eth0]\n", "x.yaml"), "x.yaml:2:12: field 'interface': must be a single value");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: eth0\n", "x.yaml"), "needs 'discovery: multicast', a 'peers' list or 'discovery: server'");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: eth0\ndiscovery: server\n", "x.yaml"),
                   "x.yaml:3:12: field 'discovery': 'server' needs field 'server'");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: eth0\ndiscovery: server\nserver: 10.0.0.256\n", "x.yaml"),
                   "x.yaml:4:9: field 'server': '10.0.0.256' is not an IPv4 address");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: eth0\ndiscovery: peers\npeers: [10.0.0.1]\nserver: 10.0.0.2\n", "x.yaml"),
                   "x.yaml:5:9: field 'server': only with 'discovery: server'");
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: eth0\ndiscovery: server\nserver: 10.0.0.2\nserver_port: 80\n", "x.yaml"),
                   "x.yaml:5:14: field 'server_port': 80 is out of range [1024, 65535]");
  EXPECT_ERROR_HAS(parse_profile("kind: [lan\n", "x.yaml"), "x.yaml:2:1: malformed YAML");
  EXPECT_ERROR_HAS(parse_profile("kind: loopback\nmax_participants_per_host: 0\n", "x.yaml"),
                   "x.yaml:2:28: field 'max_participants_per_host': 0 is out of range [1, 1000]");
  EXPECT_ERROR_HAS(parse_profile("kind: loopback\ninterface: eth0\n", "x.yaml"), "a loopback profile takes no interface");
}

TEST(NetworkProfile, ShmIsLoopbackWithSharedMemory) {
  auto p = load_profile("shm");
  EXPECT_EQ(p.name, "shm");
  EXPECT_EQ(p.kind, NetworkProfile::Kind::loopback);
  EXPECT_TRUE(p.shared_memory);
  EXPECT_FALSE(load_profile("loopback").shared_memory);
  EXPECT_TRUE(parse_profile("kind: loopback\nshared_memory: true\n", "s.yaml").shared_memory);
  EXPECT_ERROR_HAS(parse_profile("kind: lan\ninterface: lo\ndiscovery: multicast\nshared_memory: true\n", "l.yaml"),
                   "l.yaml: shared_memory is for processes of one host");
}

TEST(NetworkProfile, DiscoveryServer) {
  auto p = parse_profile("kind: lan\ninterface: eth0\ndiscovery: server\nserver: 10.0.0.2\n", "x.yaml");
  EXPECT_FALSE(p.multicast);
  EXPECT_TRUE(p.peers.empty());
  EXPECT_EQ(p.discovery_server, "10.0.0.2");
  EXPECT_EQ(p.discovery_server_port, 11811);
}

TEST(NetworkProfile, ShippedProfilesParse) {
  auto dir = std::filesystem::path(SWARM_SOURCE_DIR) / "deploy/profiles";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    auto p = load_profile(e.path().string());
    EXPECT_EQ(p.kind, NetworkProfile::Kind::lan) << e.path();
    ++n;
  }
  EXPECT_GE(n, 2);
  auto peers = load_profile("lan-peers", {dir.string()});
  EXPECT_EQ(peers.name, "lan-peers");
  EXPECT_FALSE(peers.multicast);
  EXPECT_EQ(peers.peers.size(), 4u);
}

TEST(NetworkProfile, MissingInterfaceIsRefusedAtStart) {
  NetworkProfile p = parse_profile("kind: lan\ninterface: nope0\ndiscovery: multicast\n", "lan.yaml");
  EXPECT_ERROR_HAS(validate(p), "interface 'nope0' does not exist on this host");
  p.interface_name.clear();
  EXPECT_ERROR_HAS(validate(p), "a lan profile needs an interface");
}

TEST(Participant, BadSetUpIsRefused) {
  EXPECT_ERROR_HAS(parse_backend("opendds"), "unknown backend 'opendds' (choose fast, cyclone or inproc)");
  auto o = test::options(Backend::inproc, -1);
  EXPECT_ERROR_HAS(Participant::create(o), "domain id -1 is out of range 0..230");
  o.domain_id = 231;
  EXPECT_ERROR_HAS(Participant::create(o), "domain id 231 is out of range");
  o.domain_id = 0;
  auto p = Participant::create(o);
  EndpointOptions eo;
  eo.qos = qos::telemetry();
  EXPECT_ERROR_HAS(p.writer<msg::VehiclePose>("bad-name", eo), "topic name 'bad-name' is not valid");
  EXPECT_ERROR_HAS(p.writer<msg::VehiclePose>("/abs", eo), "is not valid");
}

class VendorSetUp : public ::testing::TestWithParam<Backend> {};

TEST_P(VendorSetUp, LanProfileOnAMissingInterfaceRefusesToStart) {
  auto o = test::options(GetParam(), test::fresh_domain(170));
  o.network = parse_profile("kind: lan\ninterface: nope0\ndiscovery: multicast\n", "lan.yaml");
  EXPECT_ERROR_HAS(Participant::create(o), "interface 'nope0' does not exist");
}

INSTANTIATE_TEST_SUITE_P(, VendorSetUp, ::testing::ValuesIn([] {
                           auto v = available_backends();
                           std::erase(v, Backend::inproc);
                           return v;
                         }()),
                         [](const auto& p) { return std::string(to_string(p.param)); });

#ifdef SWARM_HAVE_FASTDDS
TEST(FastDdsSetUp, DiscoveryServerEnvironmentIsRefused) {
  setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811", 1);
  EXPECT_ERROR_HAS(Participant::create(test::options(Backend::fastdds, test::fresh_domain(170))),
                   "ROS_DISCOVERY_SERVER is set");
  unsetenv("ROS_DISCOVERY_SERVER");
}
#endif

#ifdef SWARM_HAVE_CYCLONEDDS
TEST(CycloneSetUp, OneProfilePerDomainPerProcess) {
  int domain = test::fresh_domain(170);
  auto a = Participant::create(test::options(Backend::cyclonedds, domain));
  auto o = test::options(Backend::cyclonedds, domain);
  o.network.max_participants_per_host = 200;  // a different configuration for the same domain
  EXPECT_ERROR_HAS(Participant::create(o), "already runs in this process with another network profile");
  EXPECT_NO_THROW(Participant::create(test::options(Backend::cyclonedds, domain)));
}

TEST(CycloneSetUp, EnvironmentConfigIsIgnored) {
  // CYCLONEDDS_URI would turn on multicast on every interface; the profile wins.
  setenv("CYCLONEDDS_URI", "<General><AllowMulticast>true</AllowMulticast><Interfaces><NetworkInterface autodetermine=\"true\"/></Interfaces></General>", 1);
  auto p = Participant::create(test::options(Backend::cyclonedds, test::fresh_domain(170)));
  EXPECT_NE(p.describe().find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(p.describe().find("NetworkInterface name=\"lo\""), std::string::npos);
  unsetenv("CYCLONEDDS_URI");
}
#endif

}  // namespace
}  // namespace swarm::dds
