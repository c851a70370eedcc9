#pragma once
#include <string>
namespace swarm::bench {
// `swarm bench throughput`: reliable keep-all bursts through our layer for each vendor pair
// (16-byte and 1 KiB samples), the sink in a child process, beside Cyclone's own ddsperf;
// prints the figures; returns the exit code.
int run_throughput(int samples, int domain);
// The receiving side of one pair (the child): counts `expected` samples of `size` bytes and
// writes "received first_ns last_ns" to `result_file`.
int run_sink(const std::string& backend, int domain, int size, int expected, const std::string& result_file);
}  // namespace swarm::bench
