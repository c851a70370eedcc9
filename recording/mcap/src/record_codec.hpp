// Private: little-endian encoding of MCAP fields and records, and a bounds-checked cursor
// that parses them and says which record, field and file offset was wrong.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/mcap/records.hpp"

namespace swarm::mcap::detail {

using Bytes = std::vector<std::uint8_t>;

inline void put_u8(Bytes& b, std::uint8_t v) { b.push_back(v); }
template <class T>
inline void put_le(Bytes& b, T v) {
  for (unsigned i = 0; i < sizeof(T); ++i) b.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
}
inline void put_u16(Bytes& b, std::uint16_t v) { put_le(b, v); }
inline void put_u32(Bytes& b, std::uint32_t v) { put_le(b, v); }
inline void put_u64(Bytes& b, std::uint64_t v) { put_le(b, v); }
inline void put_bytes(Bytes& b, std::span<const std::uint8_t> s) { b.insert(b.end(), s.begin(), s.end()); }
void put_string(Bytes& b, std::string_view s);
void put_string_map(Bytes& b, const std::map<std::string, std::string>& m);
void put_u16_u64_map(Bytes& b, const std::map<std::uint16_t, std::uint64_t>& m);
// Overwrites 8 bytes at `at` (used to fill a length once it is known).
void patch_u64(Bytes& b, std::size_t at, std::uint64_t v);
std::uint64_t get_u64(const std::uint8_t* p);

// Appends a whole record: opcode, length, content.
void put_record(Bytes& out, Opcode op, std::span<const std::uint8_t> content);

// Record contents (without opcode and length).
Bytes encode_header(const Header& h);
Bytes encode_schema(const Schema& s);
Bytes encode_channel(const Channel& c);
void encode_message_into(Bytes& out, const Message& m);  // whole record
Bytes encode_chunk_index(const ChunkIndex& c);
Bytes encode_statistics(const Statistics& s);

// Parses fields of one record's content. Every getter returns false once anything failed;
// error() then names the record, the field and the file offset.
class Cursor {
 public:
  Cursor(std::span<const std::uint8_t> content, std::string_view record, std::uint64_t file_offset)
      : data_(content), record_(record), base_(file_offset) {}
  bool u8(std::uint8_t& v, const char* field);
  bool u16(std::uint16_t& v, const char* field);
  bool u32(std::uint32_t& v, const char* field);
  bool u64(std::uint64_t& v, const char* field);
  bool string(std::string& v, const char* field);
  bool bytes_u32(std::vector<std::uint8_t>& v, const char* field);
  bool bytes_u64(std::span<const std::uint8_t>& v, const char* field);
  bool string_map(std::map<std::string, std::string>& v, const char* field);
  bool u16_u64_map(std::map<std::uint16_t, std::uint64_t>& v, const char* field);
  std::span<const std::uint8_t> rest() const { return data_.subspan(pos_); }
  std::size_t pos() const { return pos_; }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  bool take(std::size_t n, const char* field, const std::uint8_t*& p);
  std::span<const std::uint8_t> data_;
  std::string_view record_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
  std::string error_;
};

// Parsers: "" or what was wrong.
std::string parse_header(std::span<const std::uint8_t> c, std::uint64_t off, Header& h);
std::string parse_schema(std::span<const std::uint8_t> c, std::uint64_t off, Schema& s);
std::string parse_channel(std::span<const std::uint8_t> c, std::uint64_t off, Channel& ch);
std::string parse_message(std::span<const std::uint8_t> c, std::uint64_t off, Message& m);
std::string parse_chunk_index(std::span<const std::uint8_t> c, std::uint64_t off, ChunkIndex& ci);
std::string parse_statistics(std::span<const std::uint8_t> c, std::uint64_t off, Statistics& s);

struct ChunkHeader {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::uint64_t records_size = 0;         // compressed size
  std::uint64_t records_offset_in_content = 0;
};
// Parses the fixed part of a Chunk; `c` may hold only its first bytes, `content_length`
// is the record's full content length (the records must end exactly there).
std::string parse_chunk_header(std::span<const std::uint8_t> c, std::uint64_t content_length,
                               std::uint64_t off, ChunkHeader& h);

std::uint32_t crc32_of(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

}  // namespace swarm::mcap::detail
