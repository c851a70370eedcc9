// A fleet file (deploy/fleets/): the hosts of a LAN deployment (vehicles, base station, sim
// host), each with its address, interface and the processes it runs, plus what the whole
// fleet shares: the match manifest, DDS vendor, domain id, team partitions, discovery and
// security. `swarm launch --host NAME FLEET` starts what host NAME runs. Plain data; the
// reader throws swarm::Error naming the file, line, column and field.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/network_profile.hpp"

namespace swarm::launch {

struct FleetProcess {
  // monitor: `swarm alive`; center: `swarm center`; perception: `swarm perception` (camera poses);
  // rollout: a rollout worker (`swarm rollout`); train: a learner (`swarm train`, rank 0 the lead)
  enum class Kind { bridge, agent, record, monitor, center, perception, view, rollout, train };
  Kind kind = Kind::agent;
  int id = 0;        // agent: the vehicle id (1..2 * team_size, red first)
  std::string team;  // center: red or blue (a pfsm-drl team with a model in the manifest)
  // perception: its --camera (a device, a video file, folder:DIR, or topic: the bridge's
  // synthetic camera) and, when given, its --config and --calibration
  std::string camera, config, calibration;
  int vehicle = 0;   // perception: an onboard camera's vehicle (--vehicle; 0: a fixed camera)
  int port = 8765;   // view: its --port
  int rank = 0;      // train: its rank (0: the lead, which has the workers; 1..K-1: data-parallel learners)
};

struct FleetHost {
  std::string name;
  std::string address;         // IPv4 of `interface_name` on that host
  std::string interface_name;  // default: the fleet's
  std::vector<FleetProcess> processes;
};

// What a training fleet trains (`training:`; with `train` and `rollout` in the hosts' run lists):
// the lead learner (`train`) has every `rollout` host's worker; `train R` hosts are its
// data-parallel learners (rendezvous at the lead's address, port `store_port`).
struct FleetTraining {
  std::string config = "train/ppo.yaml";  // the training config, the same for every process
  std::string checkpoint = "model.pt";    // the lead's checkpoint, in its run folder unless absolute
  int episodes = 0;                       // 0: the config's
  int store_port = 29500;
  bool resume = true;                     // a restarted lead continues from its checkpoint
};

struct Fleet {
  std::string name;
  std::string source;                               // the file, for messages
  std::string manifest = "manifests/3v3.yaml";  // the match: scenario, deciders, matches
  std::string backend = "cyclone";
  int domain_id = 0;
  std::string interface_name = "eth0";
  enum class Discovery { multicast, peers, server };  // server: Fast DDS discovery server
  Discovery discovery = Discovery::multicast;
  std::string server_host;  // discovery server: the host that runs it (`swarm discovery-server`)
  int max_participants_per_host = 16;
  std::string red_partition = "red", blue_partition = "blue";
  std::string security;  // a folder made by `swarm security init`; "" is off
  FleetTraining training;
  bool trains = false;   // a host runs `train`
  std::vector<FleetHost> hosts;

  const FleetHost* host(const std::string& name) const;
};

// The host that runs team `team`'s command center, or nullptr.
const FleetHost* center_host(const Fleet& f, const std::string& team);
// The host that runs `swarm perception` on a fixed camera, or nullptr.
const FleetHost* perception_host(const Fleet& f);
// The host that runs `swarm perception` on vehicle `vehicle`'s onboard camera, or nullptr.
const FleetHost* onboard_perception_host(const Fleet& f, int vehicle);

// Throws swarm::Error ("fleet.yaml:12:5: field 'hosts[3].run': ...").
Fleet load_fleet(const std::string& path);
Fleet parse_fleet(const std::string& yaml_text, const std::string& source);

// The network profile host `h` uses: its interface, multicast discovery or the list of
// every host's address as unicast peers.
dds::NetworkProfile host_profile(const Fleet& f, const FleetHost& h);
// The same as profile YAML (swarm launch writes it into the run folder; --print-profile).
std::string profile_yaml(const dds::NetworkProfile& p);

}  // namespace swarm::launch
