// The model file (`--model`: libtorch's archive of the network and its settings). Its zip and
// pickle readers are libtorch's own: a finding inside them is libtorch's, but none may escape
// past load_model as anything but swarm::Error.
#include "fuzz_target.hpp"
#include "swarm/cc/ppo.hpp"
#include "swarm/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)swarm::cc::load_model(swarm::fuzz::write_input(data, size, "model.pt"));
  } catch (const swarm::Error&) {
  }
  return 0;
}
