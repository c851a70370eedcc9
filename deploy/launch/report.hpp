// What `swarm launch` prints at the end of a run: the result table of the run's results
// (swarm/launch/results.hpp, gathered from the run folder's logs), or for a fleet host without
// the bridge how each of its processes ended. Output on stdout; scripts parse it
// (tests/agent/launch_test.sh, tests/deploy/lan/); programs read `--results FILE` instead.
#pragma once

#include <string>
#include <vector>

#include "supervisor.hpp"
#include "swarm/launch/results.hpp"

namespace swarm::launch {

// The run's results from its logs in `run_dir`: the bridge's and every child's.
RunResults gather_run(const Manifest& m, const std::vector<Child>& children, const std::string& run_dir);

// The result table; false when no match finished (it says so).
bool print_results(const RunResults& r, const std::string& run_dir);

// A host without the bridge: its processes ran until stopped; how each ended.
void print_exits(const std::vector<Child>& children, const std::string& run_dir);

}  // namespace swarm::launch
