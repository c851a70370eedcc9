// The CDR codec of every message type: the first byte picks the type, the rest is the sample.
// A sample that decodes must encode again, and that encoding must decode to the same bytes;
// when it does not, the target throws a std::logic_error naming the type and the step (not a
// swarm::Error: it escapes, and libFuzzer or the replay driver reports it as a finding).
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_target.hpp"
#include "swarm/msg/type_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto types = swarm::msg::all_types();
  const auto& ts = *types[data[0] % types.size()];
  const std::span<const std::uint8_t> cdr(data + 1, size - 1);
  auto broken = [&](const std::string& step, const std::string& why) {
    return std::logic_error("cdr round trip of " + std::string(ts.name) + ": " + step + (why.empty() ? "" : ": " + why));
  };
  void* m = ts.create();
  if (ts.decode(cdr, m).empty()) {
    (void)ts.to_text(m);
    swarm::msg::KeyHash key{};
    (void)ts.key_hash(cdr, key);
    std::vector<std::uint8_t> once, twice;
    void* again = ts.create();
    std::string why;
    if (!(why = ts.encode(m, once)).empty()) throw broken("a decoded sample does not encode", why);
    if (!(why = ts.decode(once, again)).empty()) throw broken("its encoding does not decode", why);
    if (!(why = ts.encode(again, twice)).empty()) throw broken("the second decode does not encode", why);
    if (once != twice) throw broken("the two encodings differ", "");
    ts.destroy(again);
  }
  ts.destroy(m);
  return 0;
}
