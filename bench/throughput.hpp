#pragma once
#include <string>
#include <vector>
namespace swarm::bench {
// `swarm bench throughput`: reliable keep-all bursts through our layer for each vendor pair
// (16-byte and 1 KiB samples), the sink in a child process, beside Cyclone's own ddsperf;
// prints the figures; returns the exit code. `pairs`: the "source:sink" pairs measured (a pair
// left out keeps its domain id, so the others' ids do not move).
int run_throughput(int samples, int domain, const std::vector<std::string>& pairs);
// The receiving side of one pair (the child): counts `expected` samples of `size` bytes and
// writes "received first_ns last_ns" to `result_file`.
int run_sink(const std::string& backend, int domain, int size, int expected, const std::string& result_file);
}  // namespace swarm::bench
