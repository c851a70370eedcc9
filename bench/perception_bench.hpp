#pragma once
#include <string>
namespace swarm::bench {
// Prints the perception benchmark's figures (detection + pose per frame, end-to-end
// latency through `swarm perception`); returns the exit code.
int run_perception_bench(const std::string& config_file, int frames, int domain);
}  // namespace swarm::bench
