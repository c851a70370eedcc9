// What `swarm info` shows about a file: time span, size, compression, per-channel counts,
// types and rates. Uses the summary's Statistics when the file was closed, and reads every
// message when it was cut off (then `complete` is false and `warning` says where it stops).
// `verify` reads every message of a closed file too, checking every chunk's CRC: the counts
// are then what can be read, and `bad_chunks` the chunks that cannot.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "swarm/mcap/reader.hpp"

namespace swarm::mcap {

struct ChannelSummary {
  std::uint16_t id = 0;
  std::string topic;
  std::string partition;  // the channel's "partition" metadata
  std::string type;       // the schema's name
  std::string qos;        // the channel's "qos" metadata
  std::uint64_t messages = 0;
  double rate_hz = 0;     // messages over the file's duration
};

struct FileSummary {
  std::string path;
  std::uint64_t size_bytes = 0;
  std::string library;
  bool has_summary = false;
  bool complete = true;
  std::string warning;
  std::set<std::string> compressions;  // "none", "lz4", "zstd"
  std::uint64_t chunks = 0;
  std::uint64_t messages = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
  double duration_s = 0;
  std::vector<ChannelSummary> channels;
  bool verified = false;                 // every chunk was read and checked (verify, or no summary)
  std::vector<SkippedChunk> bad_chunks;  // corrupt chunks, skipped
  std::uint64_t summary_messages = 0;    // verify of a closed file: what its Statistics say
};

FileSummary summarize(Reader& reader, bool verify = false);
// The text `swarm info` prints.
std::string format_summary(const FileSummary& s);
// "2024-05-01T12:00:00.123456789Z".
std::string format_utc(std::uint64_t ns);

}  // namespace swarm::mcap
