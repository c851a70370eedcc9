// The MCAP reader (both orders, stopping and skipping at bad chunks), `swarm info`'s summary
// (with --verify) and recover, on one file.
#include "fuzz_target.hpp"
#include "swarm/core/error.hpp"
#include "swarm/mcap/file_summary.hpp"
#include "swarm/mcap/recover.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace mcap = swarm::mcap;
  const auto in = swarm::fuzz::write_input(data, size, "in.mcap");
  try {
    mcap::Reader r(in);
    std::size_t bytes = 0;
    auto count = [&](const mcap::MessageView& v) { return bytes += v.message.data.size(), true; };
    (void)r.read_messages(mcap::ReadOrder::file, count, mcap::OnBadChunk::stop);
    (void)r.read_messages(mcap::ReadOrder::log_time, count);
    (void)mcap::format_summary(mcap::summarize(r, true));
    (void)mcap::format_summary(mcap::summarize(r));
    (void)mcap::recover(in, swarm::fuzz::scratch_dir() + "/out.mcap");
  } catch (const swarm::Error&) {
  }
  return 0;
}
