#include "swarm/dds/network_profile.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::dds {

NetworkProfile loopback_profile() { return NetworkProfile{}; }

namespace {

std::string where(const std::string& source, const YAML::Mark& m) {
  if (m.line < 0) return source;
  return fmt::format("{}:{}:{}", source, m.line + 1, m.column + 1);
}

[[noreturn]] void bad(const std::string& source, const YAML::Node& n, const std::string& what) {
  throw Error(fmt::format("{}: {}", where(source, n.Mark()), what));
}

std::string scalar(const std::string& source, const YAML::Node& n, const std::string& field) {
  if (!n.IsScalar()) bad(source, n, fmt::format("field '{}' must be a single value", field));
  return n.Scalar();
}

}  // namespace

NetworkProfile parse_profile(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw Error(fmt::format("{}: malformed YAML: {}", where(source, e.mark), e.msg));
  }
  if (!root.IsMap()) throw Error(fmt::format("{}: a network profile must be a YAML mapping", source));

  NetworkProfile p;
  p.source = source;
  p.name = std::filesystem::path(source).stem().string();
  static const std::set<std::string> known{"name", "kind", "interface", "discovery", "peers",
                                           "max_participants_per_host", "server", "server_port"};
  for (const auto& kv : root) {
    auto key = kv.first.as<std::string>();
    if (!known.count(key))
      bad(source, kv.first,
          fmt::format("unknown field '{}' (known: name, kind, interface, discovery, peers, "
                      "max_participants_per_host, server, server_port)",
                      key));
  }
  if (root["name"]) p.name = scalar(source, root["name"], "name");
  if (!root["kind"]) throw Error(fmt::format("{}: missing field 'kind' (loopback or lan)", source));
  auto kind = scalar(source, root["kind"], "kind");
  if (kind == "loopback") {
    p.kind = NetworkProfile::Kind::loopback;
  } else if (kind == "lan") {
    p.kind = NetworkProfile::Kind::lan;
  } else {
    bad(source, root["kind"], fmt::format("field 'kind': expected loopback or lan, got '{}'", kind));
  }
  if (root["interface"]) p.interface_name = scalar(source, root["interface"], "interface");
  if (root["discovery"]) {
    auto d = scalar(source, root["discovery"], "discovery");
    if (d == "multicast") {
      p.multicast = true;
    } else if (d == "peers") {
      p.multicast = false;
    } else if (d == "server") {
      p.multicast = false;
      if (!root["server"])
        bad(source, root["discovery"], "field 'discovery': 'server' needs field 'server' (the discovery server's IPv4 address)");
    } else {
      bad(source, root["discovery"],
          fmt::format("field 'discovery': expected multicast, peers or server, got '{}'", d));
    }
  }
  if (auto n = root["server"]) {
    auto a = scalar(source, n, "server");
    in_addr addr{};
    if (inet_pton(AF_INET, a.c_str(), &addr) != 1)
      bad(source, n, fmt::format("field 'server': '{}' is not an IPv4 address", a));
    if (!root["discovery"] || root["discovery"].Scalar() != "server")
      bad(source, n, "field 'server': only with 'discovery: server'");
    p.discovery_server = a;
  }
  if (auto n = root["server_port"]) {
    try {
      p.discovery_server_port = n.as<int>();
    } catch (const YAML::Exception&) {
      bad(source, n, "field 'server_port' must be an integer");
    }
    if (p.discovery_server_port < 1024 || p.discovery_server_port > 65535)
      bad(source, n, "field 'server_port' must be in 1024..65535");
  }
  if (auto peers = root["peers"]) {
    if (!peers.IsSequence()) bad(source, peers, "field 'peers' must be a list of IPv4 addresses");
    for (const auto& n : peers) {
      auto a = scalar(source, n, "peers");
      in_addr addr{};
      if (inet_pton(AF_INET, a.c_str(), &addr) != 1)
        bad(source, n, fmt::format("field 'peers': '{}' is not an IPv4 address", a));
      p.peers.push_back(a);
    }
  }
  if (auto m = root["max_participants_per_host"]) {
    try {
      p.max_participants_per_host = m.as<int>();
    } catch (const YAML::Exception&) {
      bad(source, m, "field 'max_participants_per_host' must be an integer");
    }
    if (p.max_participants_per_host < 1 || p.max_participants_per_host > 1000)
      bad(source, m, "field 'max_participants_per_host' must be in 1..1000");
  }
  if (p.kind == NetworkProfile::Kind::lan) {
    if (p.interface_name.empty())
      throw Error(fmt::format("{}: a lan profile needs field 'interface'", source));
    if (!p.multicast && p.peers.empty() && p.discovery_server.empty())
      throw Error(fmt::format(
          "{}: a lan profile needs 'discovery: multicast', a 'peers' list or 'discovery: server', or nothing is found",
          source));
  } else if (!p.interface_name.empty() || p.multicast || !p.peers.empty() || !p.discovery_server.empty()) {
    throw Error(fmt::format(
        "{}: a loopback profile takes no interface, discovery or peers (it is 127.0.0.1 only)",
        source));
  }
  return p;
}

NetworkProfile load_profile(const std::string& name_or_path,
                            const std::vector<std::string>& search_dirs) {
  if (name_or_path == "loopback") return loopback_profile();
  if (name_or_path.empty())
    throw Error("network profile: empty name (use 'loopback' or a LAN profile's name or file)");
  if (name_or_path == "vendor-default" || name_or_path == "default" || name_or_path == "none")
    throw Error(fmt::format(
        "network profile '{}' refused: a vendor's default configuration multicasts discovery on "
        "every interface. Use 'loopback' (the default) or name a LAN profile",
        name_or_path));
  std::filesystem::path path;
  auto ext = std::filesystem::path(name_or_path).extension();
  if (ext == ".yaml" || ext == ".yml" || name_or_path.find('/') != std::string::npos) {
    path = name_or_path;
  } else {
    for (const auto& d : search_dirs) {
      auto candidate = std::filesystem::path(d) / (name_or_path + ".yaml");
      if (std::filesystem::exists(candidate)) {
        path = candidate;
        break;
      }
    }
    if (path.empty()) {
      std::string dirs;
      for (const auto& d : search_dirs) dirs += (dirs.empty() ? "" : ", ") + d;
      throw Error(fmt::format("unknown network profile '{}' (looked for {}.yaml in: {})",
                              name_or_path, name_or_path, dirs.empty() ? "no folder" : dirs));
    }
  }
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("network profile {}: cannot open the file", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_profile(ss.str(), path.string());
}

std::string interface_ipv4(const std::string& interface_name) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return {};
  std::string found;
  for (auto* a = list; a; a = a->ifa_next) {
    if (!a->ifa_addr || a->ifa_addr->sa_family != AF_INET) continue;
    if (interface_name != a->ifa_name) continue;
    char buf[INET_ADDRSTRLEN];
    const auto* sin = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (inet_ntop(AF_INET, &sin->sin_addr, buf, sizeof buf)) found = buf;
    break;
  }
  freeifaddrs(list);
  return found;
}

void validate(const NetworkProfile& p) {
  if (p.max_participants_per_host < 1 || p.max_participants_per_host > 1000)
    throw Error(fmt::format("network profile {}: max_participants_per_host {} is not in 1..1000",
                            p.source, p.max_participants_per_host));
  if (p.kind == NetworkProfile::Kind::loopback) {
    if (interface_ipv4("lo") != "127.0.0.1")
      throw Error("network profile loopback: interface 'lo' with 127.0.0.1 not found; refusing to "
                  "start rather than fall back to another interface");
    return;
  }
  if (p.interface_name.empty())
    throw Error(fmt::format("network profile {} ({}): a lan profile needs an interface", p.name, p.source));
  if (!p.multicast && p.peers.empty() && p.discovery_server.empty())
    throw Error(fmt::format("network profile {} ({}): a lan profile needs multicast discovery, peers or a discovery server",
                            p.name, p.source));
  if (if_nametoindex(p.interface_name.c_str()) == 0)
    throw Error(fmt::format("network profile {} ({}): interface '{}' does not exist on this host",
                            p.name, p.source, p.interface_name));
  if (interface_ipv4(p.interface_name).empty())
    throw Error(fmt::format("network profile {} ({}): interface '{}' has no IPv4 address", p.name,
                            p.source, p.interface_name));
}

}  // namespace swarm::dds
