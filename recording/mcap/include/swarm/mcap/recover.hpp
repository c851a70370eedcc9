// Rewrites an MCAP file that was cut off (a crash, kill -9, a full disk) or damaged into a
// valid, closed file with a summary, keeping every message of every complete chunk.
#pragma once

#include <optional>
#include <string>

#include "swarm/mcap/reader.hpp"
#include "swarm/mcap/writer.hpp"

namespace swarm::mcap {

struct RecoverResult {
  std::uint64_t messages = 0;  // written to the output
  std::uint64_t channels = 0;
  ReadStatus source;           // what reading the input found (where and why it stopped)
};

// Reads `in` in file order and writes `out` (which must be another path). The output's
// compression is `compression`, or else that of the input's first chunk. Throws
// swarm::Error when `in` is not MCAP or `out` cannot be written.
RecoverResult recover(const std::string& in, const std::string& out,
                      std::optional<Compression> compression = std::nullopt);

}  // namespace swarm::mcap
