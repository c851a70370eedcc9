// Writes an MCAP file: magic, Header, Schema and Channel records as they are added, then
// chunked Messages, each complete chunk followed by its MessageIndex records; close() adds
// DataEnd, the summary (Schema, Channel, ChunkIndex, Statistics), SummaryOffset records,
// Footer and magic.
//
// Durability: a chunk goes to the file (write(2)) as soon as it is complete, and, with
// `fsync_chunks`, is fsync'ed; so a crash loses at most the chunk being filled.
// Not thread-safe: one thread writes. Throws swarm::Error on I/O errors (naming the file).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/mcap/records.hpp"

namespace swarm::mcap {

struct WriterOptions {
  Compression compression = Compression::zstd;
  int compression_level = 1;                    // zstd: 1..19; lz4: 0 (fast) .. 12
  std::uint64_t chunk_size_bytes = 1 << 20;     // close a chunk once its records reach this
  bool fsync_chunks = false;                    // fsync after every chunk
  std::string profile;                          // "" (no well-known profile)
  std::string library = "swarm";
};

class Writer {
 public:
  // Creates (truncates) `path` and writes magic and Header.
  Writer(std::string path, WriterOptions options = {});
  ~Writer();  // close(), errors ignored
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids are assigned from 1; both records go to the file at once.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::span<const std::uint8_t> data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const std::map<std::string, std::string>& metadata);
  // Appends to the current chunk; writes the chunk out when it is full.
  void write(const Message& message);
  // Writes out the current chunk (if it has messages).
  void flush();
  // Finishes the file. Further calls do nothing.
  void close();

  const std::string& path() const;
  // Bytes in the file so far plus the current chunk's uncompressed records.
  std::uint64_t size_bytes() const;
  std::uint64_t message_count() const;
  // Uncompressed bytes in the chunk being filled (0: none open).
  std::uint64_t pending_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::mcap
