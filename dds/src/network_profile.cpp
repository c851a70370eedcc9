#include "swarm/dds/network_profile.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <filesystem>

#include <fmt/format.h>

#include "swarm/core/error.hpp"
#include "swarm/core/yaml.hpp"

namespace swarm::dds {

NetworkProfile loopback_profile() { return NetworkProfile{}; }

NetworkProfile shm_profile() {
  NetworkProfile p;
  p.name = "shm";
  p.shared_memory = true;
  return p;
}

namespace {

bool is_ipv4(const std::string& a) {
  in_addr addr{};
  return inet_pton(AF_INET, a.c_str(), &addr) == 1;
}

std::string ipv4(const yaml::Value& v) {
  auto a = v.text();
  if (!is_ipv4(a)) v.fail(fmt::format("'{}' is not an IPv4 address", a));
  return a;
}

// The fields of the file; the checks across fields follow in read_profile.
NetworkProfile read_fields(yaml::Fields& f, const std::string& source) {
  NetworkProfile p;
  p.source = source;
  p.name = f.text_or("name", std::filesystem::path(source).stem().string());
  p.kind = f.choice<NetworkProfile::Kind>("kind", {{"loopback", NetworkProfile::Kind::loopback},
                                                   {"lan", NetworkProfile::Kind::lan}});
  p.interface_name = f.text_or("interface", p.interface_name);
  auto discovery = f.find("discovery");
  auto d = f.choice_or("discovery", "", {"multicast", "peers", "server"});
  if (!d.empty()) p.multicast = d == "multicast";
  auto server = f.find("server");
  if (d == "server" && !server) discovery->fail("'server' needs field 'server' (the discovery server's IPv4 address)");
  if (server) {
    p.discovery_server = ipv4(*server);
    if (d != "server") server->fail("only with 'discovery: server'");
  }
  p.discovery_server_port = f.integer_or("server_port", p.discovery_server_port, 1024, 65535);
  if (auto peers = f.find("peers"))
    for (const auto& n : peers->items("a list of IPv4 addresses")) p.peers.push_back(ipv4(n));
  p.max_participants_per_host = f.integer_or("max_participants_per_host", p.max_participants_per_host, 1, 1000);
  p.shared_memory = f.boolean_or("shared_memory", p.shared_memory);
  return p;
}

NetworkProfile read_profile(const YAML::Node& node, const std::string& source) {
  NetworkProfile p;
  {
    yaml::Fields f(node, source);
    p = read_fields(f, source);
  }
  if (p.kind == NetworkProfile::Kind::lan) {
    if (p.interface_name.empty())
      throw Error(fmt::format("{}: a lan profile needs field 'interface'", source));
    if (p.shared_memory)
      throw Error(fmt::format("{}: shared_memory is for processes of one host: a loopback profile ('shm')", source));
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

}  // namespace

NetworkProfile parse_profile(const std::string& yaml_text, const std::string& source) {
  return read_profile(yaml::parse(yaml_text, source), source);
}

NetworkProfile load_profile(const std::string& name_or_path,
                            const std::vector<std::string>& search_dirs) {
  if (name_or_path == "loopback") return loopback_profile();
  if (name_or_path == "shm") return shm_profile();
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
      std::error_code ec;
      if (std::filesystem::exists(candidate, ec)) {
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
  return read_profile(yaml::load_file(path.string(), "network profile"), path.string());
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
