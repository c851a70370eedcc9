#include "swarm/launch/fleet.hpp"

#include <arpa/inet.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "swarm/core/error.hpp"
#include "swarm/dds/participant.hpp"

namespace swarm::launch {
namespace {

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    auto m = n.Mark();
    throw Error(m.line >= 0 ? fmt::format("{}:{}:{}: {}", source, m.line + 1, m.column + 1, what)
                            : fmt::format("{}: {}", source, what));
  }
  void only(const YAML::Node& map, const std::set<std::string>& known, const std::string& where) const {
    for (const auto& kv : map) {
      auto k = kv.first.as<std::string>();
      if (!known.count(k)) {
        std::string list;
        for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
        fail(kv.first, fmt::format("unknown field '{}{}' (known: {})", where, k, list));
      }
    }
  }
  template <class T>
  T get(const YAML::Node& map, const std::string& key, T fallback, const std::string& where = "") const {
    auto n = map[key];
    if (!n) return fallback;
    if (!n.IsScalar()) fail(n, fmt::format("field '{}{}' must be a single value", where, key));
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, fmt::format("field '{}{}' has the wrong type ('{}')", where, key, n.Scalar()));
    }
  }
};

bool is_ipv4(const std::string& a) {
  in_addr addr{};
  return inet_pton(AF_INET, a.c_str(), &addr) == 1;
}

FleetProcess parse_process(const Reader& r, const YAML::Node& n, const std::string& field) {
  if (!n.IsScalar())
    r.fail(n, fmt::format("field '{}': expected 'bridge', 'record', 'monitor', 'center red|blue' or 'agent N'", field));
  std::istringstream ss(n.Scalar());
  std::string word;
  ss >> word;
  FleetProcess p;
  if (word == "bridge" || word == "record") {
    p.kind = word == "bridge" ? FleetProcess::Kind::bridge : FleetProcess::Kind::record;
  } else if (word == "monitor") {
    p.kind = FleetProcess::Kind::monitor;
  } else if (word == "center") {
    p.kind = FleetProcess::Kind::center;
    if (!(ss >> p.team) || (p.team != "red" && p.team != "blue"))
      r.fail(n, fmt::format("field '{}': 'center T' needs a team, red or blue, got '{}'", field, n.Scalar()));
  } else if (word == "agent") {
    p.kind = FleetProcess::Kind::agent;
    if (!(ss >> p.id) || p.id < 1)
      r.fail(n, fmt::format("field '{}': 'agent N' needs a vehicle id N >= 1, got '{}'", field, n.Scalar()));
  } else {
    r.fail(n, fmt::format("field '{}': unknown process '{}' (bridge, record, monitor, center red|blue, agent N)", field, n.Scalar()));
  }
  std::string rest;
  if (ss >> rest) r.fail(n, fmt::format("field '{}': unexpected '{}' after '{}'", field, rest, word));
  return p;
}

}  // namespace

const FleetHost* Fleet::host(const std::string& host_name) const {
  for (const auto& h : hosts)
    if (h.name == host_name) return &h;
  return nullptr;
}

Fleet parse_fleet(const std::string& yaml_text, const std::string& source) {
  Reader r{source};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw Error(fmt::format("{}:{}:{}: malformed YAML: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) throw Error(fmt::format("fleet {}: must be a YAML mapping", source));
  r.only(root, {"name", "manifest", "backend", "domain", "network", "partitions", "security", "hosts"}, "");
  Fleet f;
  f.source = source;
  f.name = r.get<std::string>(root, "name", "fleet");
  f.manifest = r.get<std::string>(root, "manifest", f.manifest);
  f.backend = r.get<std::string>(root, "backend", f.backend);
  if (f.backend != "fast" && f.backend != "cyclone")
    r.fail(root["backend"], fmt::format("field 'backend': expected fast or cyclone, got '{}'", f.backend));
  f.domain_id = r.get<int>(root, "domain", f.domain_id);
  if (f.domain_id < 0 || f.domain_id > dds::kMaxDomainId)
    r.fail(root["domain"], fmt::format("field 'domain': {} is not in 0..{}", f.domain_id, dds::kMaxDomainId));
  if (auto n = root["network"]) {
    if (!n.IsMap()) r.fail(n, "field 'network' must be a mapping like {interface: eth0, discovery: multicast}");
    r.only(n, {"interface", "discovery", "server", "max_participants_per_host"}, "network.");
    f.interface_name = r.get<std::string>(n, "interface", f.interface_name, "network.");
    auto d = r.get<std::string>(n, "discovery", "multicast", "network.");
    if (d == "multicast") {
      f.discovery = Fleet::Discovery::multicast;
    } else if (d == "peers") {
      f.discovery = Fleet::Discovery::peers;
    } else if (d == "server") {
      f.discovery = Fleet::Discovery::server;
      f.server_host = r.get<std::string>(n, "server", "", "network.");
      if (f.server_host.empty())
        r.fail(n["discovery"], "field 'network.discovery': 'server' needs field 'network.server' (the host that runs it)");
    } else {
      r.fail(n["discovery"], fmt::format("field 'network.discovery': expected multicast, peers or server, got '{}'", d));
    }
    if (n["server"] && f.discovery != Fleet::Discovery::server)
      r.fail(n["server"], "field 'network.server': only with 'discovery: server'");
    f.max_participants_per_host = r.get<int>(n, "max_participants_per_host", f.max_participants_per_host, "network.");
    if (f.max_participants_per_host < 1 || f.max_participants_per_host > 1000)
      r.fail(n["max_participants_per_host"], "field 'network.max_participants_per_host' must be in 1..1000");
  }
  if (auto n = root["partitions"]) {
    if (!n.IsMap()) r.fail(n, "field 'partitions' must be a mapping like {red: red, blue: blue}");
    r.only(n, {"red", "blue"}, "partitions.");
    f.red_partition = r.get<std::string>(n, "red", f.red_partition, "partitions.");
    f.blue_partition = r.get<std::string>(n, "blue", f.blue_partition, "partitions.");
    if (f.red_partition.empty() || f.red_partition == f.blue_partition)
      r.fail(n, "field 'partitions': the two teams need two different, non-empty partitions");
  }
  f.security = r.get<std::string>(root, "security", "");
  if (f.security == "none" || f.security == "off") f.security.clear();

  auto hosts = root["hosts"];
  if (!hosts || !hosts.IsSequence() || hosts.size() == 0)
    throw Error(fmt::format("{}: field 'hosts' must be a non-empty list of {{name, address, run}}", source));
  std::set<std::string> names, addresses;
  std::set<int> agents;
  std::set<std::string> centers;
  int bridges = 0;
  for (std::size_t i = 0; i < hosts.size(); ++i) {
    const auto& n = hosts[i];
    auto where = fmt::format("hosts[{}].", i);
    if (!n.IsMap()) r.fail(n, fmt::format("field 'hosts[{}]' must be a mapping {{name, address, run}}", i));
    r.only(n, {"name", "address", "interface", "run"}, where);
    FleetHost h;
    h.name = r.get<std::string>(n, "name", "", where);
    if (h.name.empty()) r.fail(n, fmt::format("field '{}name' is missing", where));
    if (!names.insert(h.name).second) r.fail(n["name"], fmt::format("field '{}name': host '{}' is named twice", where, h.name));
    h.address = r.get<std::string>(n, "address", "", where);
    if (!is_ipv4(h.address))
      r.fail(n["address"] ? n["address"] : n, fmt::format("field '{}address': '{}' is not an IPv4 address", where, h.address));
    if (!addresses.insert(h.address).second)
      r.fail(n["address"], fmt::format("field '{}address': {} is used by two hosts", where, h.address));
    h.interface_name = r.get<std::string>(n, "interface", f.interface_name, where);
    if (auto run = n["run"]) {
      if (!run.IsSequence()) r.fail(run, fmt::format("field '{}run' must be a list like [bridge] or [agent 1]", where));
      for (std::size_t k = 0; k < run.size(); ++k) {
        auto p = parse_process(r, run[k], fmt::format("{}run[{}]", where, k));
        if (p.kind == FleetProcess::Kind::bridge) ++bridges;
        if (p.kind == FleetProcess::Kind::agent && !agents.insert(p.id).second)
          r.fail(run[k], fmt::format("field '{}run[{}]': agent {} runs on two hosts", where, k, p.id));
        if (p.kind == FleetProcess::Kind::center && !centers.insert(p.team).second)
          r.fail(run[k], fmt::format("field '{}run[{}]': team {}'s command center runs twice", where, k, p.team));
        h.processes.push_back(p);
      }
    }
    f.hosts.push_back(std::move(h));
  }
  if (bridges != 1) throw Error(fmt::format("{}: a fleet runs exactly one bridge; this one has {}", source, bridges));
  if (f.discovery == Fleet::Discovery::server) {
    const auto& n = root["network"]["server"];
    if (!f.host(f.server_host))
      r.fail(n, fmt::format("field 'network.server': no host named '{}' in 'hosts'", f.server_host));
    if (f.backend != "fast")
      r.fail(root["network"]["discovery"],
             fmt::format("field 'network.discovery': 'server' is a Fast DDS option (this fleet's backend is {})", f.backend));
    // Tried: with DDS Security the clients of the server discovered (almost) nobody with
    // Fast DDS 2.9 (docs/lan.md, Known limits). Refused rather than started broken.
    if (!f.security.empty())
      r.fail(root["security"], "field 'security': a secure fleet cannot use 'discovery: server' (with Fast DDS 2.9 "
                               "its clients did not discover each other; docs/lan.md); use multicast or peers");
  }
  return f;
}

const FleetHost* center_host(const Fleet& f, const std::string& team) {
  for (const auto& h : f.hosts)
    for (const auto& p : h.processes)
      if (p.kind == FleetProcess::Kind::center && p.team == team) return &h;
  return nullptr;
}

Fleet load_fleet(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("fleet {}: cannot open the file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_fleet(ss.str(), path);
}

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
