// Reads an MCAP file. The constructor checks the magic and the Header, then reads the
// summary through the Footer; when there is none (a file cut off while recording, or
// written without one) or it does not check out, it scans the data section record by
// record instead, and stops at the first record that is cut off or malformed.
//
// read_messages() yields every message of every complete chunk, in file or log-time order,
// verifying each chunk's CRC, and returns a status that says whether the whole file was
// read and, if not, where and why it stopped. A corrupt chunk (its CRC, its compression, its
// records) is skipped and reading goes on with the next one, as the MCAP reference readers do;
// the status lists the chunks it skipped. Bad input never throws from read_messages()
// and never crashes: every length is checked against the file's size.
// Not thread-safe; one Reader per thread.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/mcap/records.hpp"

namespace swarm::mcap {

// A chunk read_messages() passed over: where (the Chunk record's byte offset), its messages' log
// times (as the index says) and why ("uncompressed_crc is ... (the chunk is corrupt)").
struct SkippedChunk {
  std::uint64_t offset = 0;
  std::uint64_t start_ns = 0, end_ns = 0;
  std::string why;
};

// "chunk at byte 245699, log time 1797878388.374348 to 1797878388.551295 s: uncompressed_crc ...".
std::string describe(const SkippedChunk& c);

struct ReadStatus {
  bool ok = true;            // everything read and verified (no chunk skipped)
  bool truncated = false;    // the file ends before its DataEnd record: it was cut off
  std::string message;       // "" when ok; otherwise where (byte offset) and why it stopped
  std::uint64_t stop_offset = 0;  // the byte offset of the first record not read
  std::uint64_t messages = 0;     // messages yielded (read_messages)
  std::uint64_t chunks = 0;       // chunks decoded (read_messages)
  std::vector<SkippedChunk> skipped;  // corrupt chunks passed over (OnBadChunk::skip)
};

struct MessageView {
  const Channel& channel;
  const Schema* schema;  // nullptr when the channel has none
  Message message;       // data valid during the callback only
};

enum class ReadOrder { file, log_time };
// What read_messages() does at a corrupt chunk: pass over it (the default), or stop there.
enum class OnBadChunk { skip, stop };

class Reader {
 public:
  // Throws swarm::Error, naming the file, when it cannot be opened, is not MCAP (magic) or
  // does not start with a Header record. A file cut off later does not throw.
  explicit Reader(std::string path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::string& path() const;
  std::uint64_t file_size() const;
  const Header& header() const;
  // A valid Footer and summary section were read (the file was closed properly).
  bool has_summary() const;
  // Known so far: from the summary, or the data section's records up to where the scan
  // stopped (read_messages() adds those it finds inside chunks).
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  // One per chunk: from the summary, or built by the scan (no message index offsets).
  const std::vector<ChunkIndex>& chunk_indexes() const;
  // The summary's Statistics record, if there was one.
  const std::optional<Statistics>& statistics() const;
  // How the structure was read: ok, or what was cut off or did not check out.
  const ReadStatus& index_status() const;

  // Calls `on_message` for each message until it returns false. A chunk that fails its CRC
  // or does not decode is skipped (`on_bad` skip: none of its messages in log-time order; in
  // file order those before its first bad record, when it has no CRC) or ends the pass
  // (`on_bad` stop, after yielding the messages before it). A chunk cut off by the end of the
  // file ends it either way.
  ReadStatus read_messages(ReadOrder order, const std::function<bool(const MessageView&)>& on_message,
                           OnBadChunk on_bad = OnBadChunk::skip);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::mcap
