// A launch manifest: which processes run a match set on one machine (deploy/manifests/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace swarm::launch {

// Files (scenario, policy, model) as data::find() gives them: beside the manifest, in the
// working directory, in the data folders; a name found nowhere as written.
struct TeamEntry {
  std::string decider = "fsm";
  std::string policy;  // pfsm-rl policy file
  std::string model;   // pfsm-drl: the command center's model (swarm center runs for the team)
  std::string plugin;  // plugin: the decider plugin's shared library (swarm/agent/plugin_abi.hpp)
};

struct Manifest {
  std::string name;
  std::string scenario = "scenarios/paper-3v3.yaml";
  int team_size = 3;
  int matches = 1;
  std::uint64_t seed = 1;
  bool lockstep = true;
  double speed = 1.0;  // real time: sim seconds per wall second
  std::string backend = "cyclone";
  double decision_period_s = 0.2;
  TeamEntry red, blue{"ifelse", {}, {}, {}};
  bool record = false;
  int view_port = 0;        // > 0: `swarm view` on this port (127.0.0.1) beside the match (issue #20)
  std::string network = "loopback";  // every process's profile on this host: loopback or shm (issue #16)
  bool perception = false;  // `swarm perception` on the scenario's synthetic camera (issue #7)
  // `swarm relay` beside the match, agents reading their teammates' states from its batches:
  // n datagrams a decision instead of n(n-1) (large teams on one host; issue #16)
  bool team_relay = false;
  // `swarm perception --vehicle N` for each: the scenario's onboard cameras (issue #18)
  std::vector<int> onboard_perception;
};

// Throws swarm::Error naming the file, line and field.
Manifest load_manifest(const std::string& path);

}  // namespace swarm::launch
