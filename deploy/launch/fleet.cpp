#include "swarm/launch/fleet.hpp"

#include <arpa/inet.h>

#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/core/yaml.hpp"
#include "swarm/dds/participant.hpp"

namespace swarm::launch {
namespace {

bool is_ipv4(const std::string& a) {
  in_addr addr{};
  return inet_pton(AF_INET, a.c_str(), &addr) == 1;
}

constexpr const char* kProcesses =
    "bridge, record, monitor, view [PORT], center red|blue, agent N, perception CAMERA [vehicle=N], rollout, train [RANK]";

// "perception CAMERA [config=FILE] [calibration=FILE] [vehicle=N]": the rest of the entry after
// the word.
void parse_perception(const yaml::Value& n, std::istringstream& ss, FleetProcess& p) {
  if (!(ss >> p.camera))
    n.fail("'perception CAMERA' needs a camera: a device (/dev/video0), a video file, folder:DIR, or topic (the "
           "bridge's synthetic camera)");
  for (std::string word; ss >> word;) {
    const auto eq = word.find('=');
    const auto key = word.substr(0, eq), value = eq == std::string::npos ? "" : word.substr(eq + 1);
    if (key == "vehicle" && eq != std::string::npos) {
      std::istringstream v(value);
      std::string rest;
      if (p.vehicle) n.fail("'vehicle' given twice");
      if (!(v >> p.vehicle) || p.vehicle < 1 || (v >> rest))
        n.fail(fmt::format("'vehicle=' needs a vehicle id N >= 1, got '{}'", value));
      continue;
    }
    std::string* into = key == "config" ? &p.config : key == "calibration" ? &p.calibration : nullptr;
    if (!into || eq == std::string::npos)
      n.fail(fmt::format("unexpected '{}' after 'perception {}' (config=FILE, calibration=FILE or vehicle=N)", word,
                         p.camera));
    if (value.empty()) n.fail(fmt::format("'{}=' needs a file", key));
    if (!into->empty()) n.fail(fmt::format("'{}' given twice", key));
    *into = value;
  }
}

FleetProcess parse_process(const yaml::Value& n) {
  if (!n.node().IsScalar()) n.fail(fmt::format("expected a process ({})", kProcesses));
  const auto text = n.text();
  std::istringstream ss(text);
  std::string word;
  ss >> word;
  FleetProcess p;
  if (word == "bridge" || word == "record") {
    p.kind = word == "bridge" ? FleetProcess::Kind::bridge : FleetProcess::Kind::record;
  } else if (word == "monitor") {
    p.kind = FleetProcess::Kind::monitor;
  } else if (word == "view") {
    p.kind = FleetProcess::Kind::view;
    if (!(ss >> std::ws).eof() && (!(ss >> p.port) || p.port < 1 || !limits::kPort.contains(p.port)))
      n.fail(fmt::format("'view PORT' needs a TCP port from 1 to 65535, got '{}'", text));
  } else if (word == "center") {
    p.kind = FleetProcess::Kind::center;
    if (!(ss >> p.team) || (p.team != "red" && p.team != "blue"))
      n.fail(fmt::format("'center T' needs a team, red or blue, got '{}'", text));
  } else if (word == "agent") {
    p.kind = FleetProcess::Kind::agent;
    if (!(ss >> p.id) || p.id < 1) n.fail(fmt::format("'agent N' needs a vehicle id N >= 1, got '{}'", text));
  } else if (word == "rollout") {
    p.kind = FleetProcess::Kind::rollout;
  } else if (word == "train") {
    p.kind = FleetProcess::Kind::train;
    if (!(ss >> std::ws).eof() && (!(ss >> p.rank) || !limits::kLearners.contains(p.rank + 1)))
      n.fail(fmt::format("'train RANK' needs a rank from 0 to {}, got '{}'", limits::kLearners.hi - 1, text));
  } else if (word == "perception") {
    p.kind = FleetProcess::Kind::perception;
    parse_perception(n, ss, p);
    return p;
  } else {
    n.fail(fmt::format("unknown process '{}' ({})", text, kProcesses));
  }
  std::string rest;
  if (ss >> rest) n.fail(fmt::format("unexpected '{}' after '{}'", rest, word));
  return p;
}

// The nodes that later checks across fields point at.
struct Marks {
  std::optional<yaml::Value> discovery, server, security;
};

void read_network(yaml::Fields& root, Fleet& f, Marks& marks) {
  if (!root.has("network")) return;
  auto n = root.sub("network", "{interface: eth0, discovery: multicast}");
  f.interface_name = n.text_or("interface", f.interface_name);
  marks.discovery = n.find("discovery");
  f.discovery = n.choice_or<Fleet::Discovery>("discovery", f.discovery,
                                              {{"multicast", Fleet::Discovery::multicast},
                                               {"peers", Fleet::Discovery::peers},
                                               {"server", Fleet::Discovery::server}});
  marks.server = n.find("server");
  if (marks.server) f.server_host = marks.server->text();
  if (f.discovery == Fleet::Discovery::server && f.server_host.empty())
    marks.discovery->fail("'server' needs field 'network.server' (the host that runs it)");
  if (marks.server && f.discovery != Fleet::Discovery::server) marks.server->fail("only with 'discovery: server'");
  f.max_participants_per_host = n.integer_or("max_participants_per_host", f.max_participants_per_host, 1, 1000);
}

void read_partitions(yaml::Fields& root, Fleet& f) {
  if (!root.has("partitions")) return;
  auto n = root.sub("partitions", "{red: red, blue: blue}");
  f.red_partition = n.text_or("red", f.red_partition);
  f.blue_partition = n.text_or("blue", f.blue_partition);
  if (f.red_partition.empty() || f.red_partition == f.blue_partition)
    n.fail("the two teams need two different, non-empty partitions");
}

void read_hosts(yaml::Fields& root, Fleet& f) {
  std::set<std::string> names, addresses;
  std::set<int> agents, onboard;
  std::set<std::string> centers;
  std::set<int> ranks;
  int bridges = 0, perceptions = 0, rollouts = 0;
  for (const auto& item : root.get("hosts").items("a non-empty list of {name, address, run}", 1)) {
    auto n = item.fields("{name, address, run}");
    FleetHost h;
    auto name = n.get("name");
    h.name = name.text();
    if (h.name.empty()) name.fail("must not be empty");
    if (!names.insert(h.name).second) name.fail(fmt::format("host '{}' is named twice", h.name));
    auto address = n.get("address");
    h.address = address.text();
    if (!is_ipv4(h.address)) address.fail(fmt::format("'{}' is not an IPv4 address", h.address));
    if (!addresses.insert(h.address).second) address.fail(fmt::format("{} is used by two hosts", h.address));
    h.interface_name = n.text_or("interface", f.interface_name);
    if (auto run = n.find("run")) {
      for (const auto& r : run->items("a list like [bridge] or [agent 1]")) {
        auto p = parse_process(r);
        if (p.kind == FleetProcess::Kind::bridge) ++bridges;
        if (p.kind == FleetProcess::Kind::agent && !agents.insert(p.id).second)
          r.fail(fmt::format("agent {} runs on two hosts", p.id));
        if (p.kind == FleetProcess::Kind::center && !centers.insert(p.team).second)
          r.fail(fmt::format("team {}'s command center runs twice", p.team));
        if (p.kind == FleetProcess::Kind::train && !ranks.insert(p.rank).second)
          r.fail(fmt::format("learner rank {} runs twice", p.rank));
        rollouts += p.kind == FleetProcess::Kind::rollout;
        // One fixed camera's poses per fleet (its security identity is "perception"), and one
        // onboard camera's per vehicle ("perception-N").
        if (p.kind == FleetProcess::Kind::perception && p.vehicle == 0 && ++perceptions > 1)
          r.fail("perception runs twice: a fleet has one perception process on a fixed camera");
        if (p.kind == FleetProcess::Kind::perception && p.vehicle > 0 && !onboard.insert(p.vehicle).second)
          r.fail(fmt::format("perception of vehicle {}'s onboard camera runs twice", p.vehicle));
        h.processes.push_back(p);
      }
    }
    f.hosts.push_back(std::move(h));
  }
  f.trains = !ranks.empty();
  if (rollouts > 0 && !f.trains)
    throw Error(fmt::format("{}: {} host(s) run 'rollout', but no host runs 'train' (the learner they serve)", f.source,
                            rollouts));
  if (f.trains && (!ranks.count(0) || *ranks.rbegin() != static_cast<int>(ranks.size()) - 1))
    throw Error(fmt::format("{}: the learners' ranks must be 0 ('train', the lead) to K-1, one each; they are {}",
                            f.source, fmt::join(ranks, ", ")));
  // A fleet plays matches (one bridge) or trains (no bridge needed), or both.
  if (bridges > 1 || (bridges == 0 && !f.trains))
    throw Error(fmt::format("{}: a fleet runs exactly one bridge (or, a training fleet, none); this one has {}", f.source,
                            bridges));
}

void read_training(yaml::Fields& root, Fleet& f) {
  if (!root.has("training")) return;
  auto n = root.sub("training", "{config: train/ppo.yaml, checkpoint: model.pt}");
  f.training.config = data::find(n.text_or("config", f.training.config), f.source);
  f.training.checkpoint = n.text_or("checkpoint", f.training.checkpoint);
  f.training.episodes = n.integer_or("episodes", 0, 0, limits::kEpisodes.hi);
  f.training.store_port = n.integer_or("store_port", f.training.store_port, 1, 65535);
  f.training.resume = n.boolean_or("resume", f.training.resume);
}

Fleet read_fleet(const YAML::Node& node, const std::string& source) {
  yaml::Fields root(node, source);
  Fleet f;
  Marks marks;
  f.source = source;
  f.name = root.text_or("name", "fleet");
  f.manifest = data::find(root.text_or("manifest", f.manifest), source);
  f.backend = root.choice_or("backend", f.backend, {"fast", "cyclone"});
  f.domain_id = root.integer_or("domain", f.domain_id, limits::kDomainId);
  read_network(root, f, marks);
  read_partitions(root, f);
  marks.security = root.find("security");
  if (marks.security) f.security = marks.security->text();
  if (f.security == "none" || f.security == "off") f.security.clear();
  const bool has_training = root.has("training");
  read_training(root, f);
  read_hosts(root, f);
  if (has_training && !f.trains) throw Error(fmt::format("{}: field 'training': no host runs 'train'", f.source));
  if (f.discovery == Fleet::Discovery::server) {
    if (!f.host(f.server_host)) marks.server->fail(fmt::format("no host named '{}' in 'hosts'", f.server_host));
    if (f.backend != "fast")
      marks.discovery->fail(fmt::format("'server' is a Fast DDS option (this fleet's backend is {})", f.backend));
    // Tried: with DDS Security the clients of the server discovered (almost) nobody with
    // Fast DDS 2.9 (docs/lan.md, Known limits). Refused rather than started broken.
    if (!f.security.empty())
      marks.security->fail("a secure fleet cannot use 'discovery: server' (with Fast DDS 2.9 "
                           "its clients did not discover each other; docs/lan.md); use multicast or peers");
  }
  root.finish();
  return f;
}

}  // namespace

const FleetHost* Fleet::host(const std::string& host_name) const {
  for (const auto& h : hosts)
    if (h.name == host_name) return &h;
  return nullptr;
}

Fleet parse_fleet(const std::string& yaml_text, const std::string& source) {
  return read_fleet(yaml::parse(yaml_text, source), source);
}

const FleetHost* center_host(const Fleet& f, const std::string& team) {
  for (const auto& h : f.hosts)
    for (const auto& p : h.processes)
      if (p.kind == FleetProcess::Kind::center && p.team == team) return &h;
  return nullptr;
}

const FleetHost* perception_host(const Fleet& f) {
  for (const auto& h : f.hosts)
    for (const auto& p : h.processes)
      if (p.kind == FleetProcess::Kind::perception && p.vehicle == 0) return &h;
  return nullptr;
}

const FleetHost* onboard_perception_host(const Fleet& f, int vehicle) {
  for (const auto& h : f.hosts)
    for (const auto& p : h.processes)
      if (p.kind == FleetProcess::Kind::perception && p.vehicle == vehicle) return &h;
  return nullptr;
}

Fleet load_fleet(const std::string& path) { return read_fleet(yaml::load_file(path, "fleet"), path); }

dds::NetworkProfile host_profile(const Fleet& f, const FleetHost& h) {
  dds::NetworkProfile p;
  p.name = f.name + "-" + h.name;
  p.kind = dds::NetworkProfile::Kind::lan;
  p.interface_name = h.interface_name;
  p.multicast = f.discovery == Fleet::Discovery::multicast;
  if (f.discovery == Fleet::Discovery::peers)
    for (const auto& other : f.hosts) p.peers.push_back(other.address);
  if (f.discovery == Fleet::Discovery::server) p.discovery_server = f.host(f.server_host)->address;
  p.max_participants_per_host = f.max_participants_per_host;
  p.source = f.source + " (host " + h.name + ")";
  return p;
}

std::string profile_yaml(const dds::NetworkProfile& p) {
  std::string out = fmt::format("# generated from {}\nname: {}\n", p.source, p.name);
  if (p.kind == dds::NetworkProfile::Kind::loopback) return out + "kind: loopback\n";
  out += fmt::format("kind: lan\ninterface: {}\ndiscovery: {}\n", p.interface_name,
                     p.multicast ? "multicast" : !p.discovery_server.empty() ? "server" : "peers");
  if (!p.discovery_server.empty())
    out += fmt::format("server: {}\nserver_port: {}\n", p.discovery_server, p.discovery_server_port);
  if (!p.peers.empty()) {
    out += "peers: [";
    for (std::size_t i = 0; i < p.peers.size(); ++i) out += (i ? ", " : "") + p.peers[i];
    out += "]\n";
  }
  return out + fmt::format("max_participants_per_host: {}\n", p.max_participants_per_host);
}

}  // namespace swarm::launch
