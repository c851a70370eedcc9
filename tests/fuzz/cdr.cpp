// The CDR codec of every message type: the first byte picks the type, the rest is the sample.
// A sample that decodes must encode again, and that encoding must decode to the same bytes.
#include <cstdlib>
#include <vector>

#include "fuzz_target.hpp"
#include "swarm/msg/type_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto types = swarm::msg::all_types();
  const auto& ts = *types[data[0] % types.size()];
  const std::span<const std::uint8_t> cdr(data + 1, size - 1);
  void* m = ts.create();
  if (ts.decode(cdr, m).empty()) {
    (void)ts.to_text(m);
    swarm::msg::KeyHash key{};
    (void)ts.key_hash(cdr, key);
    std::vector<std::uint8_t> once, twice;
    if (!ts.encode(m, once).empty()) std::abort();  // what decoded must encode
    void* again = ts.create();
    if (!ts.decode(once, again).empty() || !ts.encode(again, twice).empty() || once != twice) std::abort();
    ts.destroy(again);
  }
  ts.destroy(m);
  return 0;
}
