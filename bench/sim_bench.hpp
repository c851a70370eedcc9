#pragma once
#include <string>
namespace swarm::bench {
// Prints the simulation benchmark's figures; returns the exit code.
int run_sim_bench(const std::string& scenario_file, int steps, int lockstep_ticks);
}  // namespace swarm::bench
