// Where a participant may talk. The default is `loopback` (127.0.0.1 only, no multicast),
// applied in code; anything else must be asked for by name or file. A participant that
// cannot apply its profile refuses to start (throws swarm::Error).
#pragma once

#include <string>
#include <vector>

namespace swarm::dds {

struct NetworkProfile {
  enum class Kind { loopback, lan };

  std::string name = "loopback";
  Kind kind = Kind::loopback;
  std::string interface_name;           // lan: the one interface to use, e.g. "eth0"
  bool multicast = false;               // lan: SPDP multicast discovery on that interface
  std::vector<std::string> peers;       // lan: unicast discovery peers (IPv4 addresses)
  // lan, Fast DDS only ("discovery: server"): every participant is a CLIENT of the discovery
  // server at this address and port (`swarm discovery-server` on that host is the SERVER).
  std::string discovery_server;
  int discovery_server_port = 11811;
  int max_participants_per_host = 128;  // discovery probes this many participant ids per peer
  // loopback only ("shm", or `shared_memory: true`): samples between processes of this host
  // travel through shared memory where the vendor can (Fast DDS: its SHM transport, with
  // discovery still starting on 127.0.0.1), else on loopback UDP, said once in the log
  // (Cyclone DDS 0.10: see the backend).
  bool shared_memory = false;
  std::string source = "built-in";      // the file it was read from, for messages
};

// The built-in default, and the built-in same-host profile "shm" (loopback + shared memory).
NetworkProfile loopback_profile();
NetworkProfile shm_profile();

// `name_or_path` is "loopback", "shm", a file path ending in .yaml/.yml, or the name of a file
// NAME.yaml in one of `search_dirs`. Throws swarm::Error naming the file, line and field.
NetworkProfile load_profile(const std::string& name_or_path,
                            const std::vector<std::string>& search_dirs = {});

// Parse profile YAML text (`source` names it in errors).
NetworkProfile parse_profile(const std::string& yaml_text, const std::string& source);

// Checks a profile against this host (interfaces exist, addresses parse, limits sane);
// throws swarm::Error otherwise. Every backend calls it before creating a participant.
void validate(const NetworkProfile& p);

// The IPv4 address of a named interface, or "" if it has none.
std::string interface_ipv4(const std::string& interface_name);

}  // namespace swarm::dds
