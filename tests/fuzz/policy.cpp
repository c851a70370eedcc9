// The linear policy file (`--policy`, a text table of weights).
#include "fuzz_target.hpp"
#include "swarm/agent/decider.hpp"
#include "swarm/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)swarm::agent::load_linear_policy(swarm::fuzz::write_input(data, size, "policy.txt"));
  } catch (const swarm::Error&) {
  }
  return 0;
}
