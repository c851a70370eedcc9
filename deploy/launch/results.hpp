// What `swarm launch` prints at the end of a run, read from the children's logs in the run
// folder: the result table (the bridge's "match" lines, the agents' "figures" lines), or for
// a fleet host without the bridge how each of its processes ended. Output on stdout; scripts
// parse it (tests/agent/launch_test.sh, tests/deploy/lan/).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "supervisor.hpp"
#include "swarm/launch/plan.hpp"

namespace swarm::launch {

// The result table of `plan`'s matches; false when no match finished (it says so).
bool print_results(const Plan& plan, const std::vector<Child>& children, const std::string& run_dir);

// A host without the bridge: its processes ran until stopped; how each ended.
void print_exits(const std::vector<Child>& children, const std::string& run_dir);

}  // namespace swarm::launch
