// What `swarm launch` starts, as data: the processes of a manifest's match set on one machine,
// or of one host of a fleet (fleet.hpp), with their command lines, environment and logs, in
// start order, plus the files the launcher writes before starting them. Pure: no processes,
// no files, no clock (the run folder and the folder of the executables are inputs); bad
// combinations of manifest and fleet throw swarm::Error naming the fleet file and the field.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarm/launch/fleet.hpp"
#include "swarm/launch/manifest.hpp"

namespace swarm::launch {

// The command line's overrides of a manifest; zero, empty, false and -1 leave its value.
struct Overrides {
  int matches = 0;
  int team_size = 0;
  std::string scenario;
  double decision_period_s = 0;
  std::int64_t seed = -1;
  bool record = false;    // true: record every topic
  int view_port = 0;      // > 0: swarm view on this port
  bool realtime = false;  // true: real time instead of lockstep
  double speed = 0;       // real time: sim seconds per wall second
  std::string network;    // loopback or shm (one host)
  bool team_relay = false;  // true: the team relay (swarm relay)
};

// The one place where the flags change a manifest.
void apply_overrides(Manifest& m, const Overrides& o);

// What the plan takes besides the manifest and the fleet.
struct PlanOptions {
  std::string run_dir;  // the run folder: logs, network.yaml, match.mcap
  std::string bin_dir;  // the folder of the swarm-* executables
  std::optional<int> domain;  // DDS domain id (--domain); default: the fleet's, else 0
  int max_steps = 0;           // time limit of a match in steps; 0: the scenario's
  std::string log_level = "info";
};

struct Process {
  std::string name;               // "bridge", "agent-01", "center-red", ...: also pids.txt's
  std::vector<std::string> argv;  // argv[0] is the executable's path
  // Variables set on top of the launcher's own environment, which every child inherits
  // (none so far: every setting travels as a flag).
  std::vector<std::pair<std::string, std::string>> env;
  std::string log;         // run_dir/NAME.log: the child's stdout and stderr
  bool essential = false;  // the bridge, a learner, a rollout worker: when it ends, the run ends
};

struct PlanFile {
  std::string path;  // in the run folder
  std::string text;
};

struct Plan {
  Manifest manifest;  // as run: the overrides and the fleet's backend and name applied
  int domain = 0;
  std::vector<PlanFile> files;       // written before any process starts
  std::vector<Process> processes;    // in start order
  bool has_bridge = false;           // false: a fleet host whose processes run until stopped
  std::string view_url;              // where the plan's `swarm view` serves its page ("" : none)
};

// The name of a run: the manifest's, or "FLEET-HOST" for a fleet host (`host` non-null
// with `fleet`). The default run folder is runs/NAME-<UTC time>.
std::string run_name(const Manifest& m, const Fleet* fleet, const FleetHost* host);

// Everything `m` runs here (fleet == nullptr), or host `host` of `fleet`'s share of it (the
// fleet's manifest, already loaded as `m`). Throws swarm::Error when the fleet and the
// manifest disagree (an agent id beyond the teams, a command center without a model, ...).
Plan make_plan(const Manifest& m, const Fleet* fleet, const FleetHost* host, const PlanOptions& o);

// A process as a shell line: NAME=VALUE ... then the arguments, space-separated.
std::string command_line(const Process& p);

}  // namespace swarm::launch
