// The MCAP records this library reads and writes (https://mcap.dev/spec, major version 0):
// opcodes, the plain structs of the records, and the chunk compressions. No I/O here.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::mcap {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': the first and last eight bytes of every file.
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
// Every record: opcode (1 byte) + content length (uint64).
inline constexpr std::uint64_t kRecordPrefixBytes = 9;

enum class Opcode : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

// "Chunk", "Message", ... or "opcode 0x42" for one this library does not know.
std::string opcode_name(std::uint8_t opcode);

enum class Compression { none, lz4, zstd };
// The name in a Chunk record: "", "lz4", "zstd".
std::string_view chunk_name(Compression c);
// The name users type: "none", "lz4", "zstd"; parse throws swarm::Error on anything else.
std::string_view to_string(Compression c);
Compression parse_compression(std::string_view s);

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  std::uint16_t id = 0;  // never 0 in a file
  std::string name;      // e.g. "swarm_idl::VehiclePose"
  std::string encoding;  // e.g. "omgidl"
  std::vector<std::uint8_t> data;
  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
  bool operator==(const Channel&) const = default;
};

// A message as written or read; `data` is borrowed (valid for the call it is passed to).
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;      // when it was recorded
  std::uint64_t publish_time_ns = 0;  // when it was published (log time if unknown)
  std::span<const std::uint8_t> data;
};

struct ChunkIndex {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0;  // file offset of the Chunk record's opcode
  std::uint64_t chunk_length = 0;        // the whole record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;  // as in the chunk: "", "lz4", "zstd"
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

}  // namespace swarm::mcap
