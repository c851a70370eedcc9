#include "record_codec.hpp"

#include <zlib.h>

#include <fmt/format.h>

#include <limits>

namespace swarm::mcap::detail {

void put_string(Bytes& b, std::string_view s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  b.insert(b.end(), s.begin(), s.end());
}

void put_string_map(Bytes& b, const std::map<std::string, std::string>& m) {
  Bytes body;
  for (const auto& [k, v] : m) {
    put_string(body, k);
    put_string(body, v);
  }
  put_u32(b, static_cast<std::uint32_t>(body.size()));
  put_bytes(b, body);
}

void put_u16_u64_map(Bytes& b, const std::map<std::uint16_t, std::uint64_t>& m) {
  put_u32(b, static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    put_u16(b, k);
    put_u64(b, v);
  }
}

void patch_u64(Bytes& b, std::size_t at, std::uint64_t v) {
  for (unsigned i = 0; i < 8; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

void put_record(Bytes& out, Opcode op, std::span<const std::uint8_t> content) {
  put_u8(out, static_cast<std::uint8_t>(op));
  put_u64(out, content.size());
  put_bytes(out, content);
}

Bytes encode_header(const Header& h) {
  Bytes b;
  put_string(b, h.profile);
  put_string(b, h.library);
  return b;
}

Bytes encode_schema(const Schema& s) {
  Bytes b;
  put_u16(b, s.id);
  put_string(b, s.name);
  put_string(b, s.encoding);
  put_u32(b, static_cast<std::uint32_t>(s.data.size()));
  put_bytes(b, s.data);
  return b;
}

Bytes encode_channel(const Channel& c) {
  Bytes b;
  put_u16(b, c.id);
  put_u16(b, c.schema_id);
  put_string(b, c.topic);
  put_string(b, c.message_encoding);
  put_string_map(b, c.metadata);
  return b;
}

void encode_message_into(Bytes& out, const Message& m) {
  put_u8(out, static_cast<std::uint8_t>(Opcode::message));
  put_u64(out, 2 + 4 + 8 + 8 + m.data.size());
  put_u16(out, m.channel_id);
  put_u32(out, m.sequence);
  put_u64(out, m.log_time_ns);
  put_u64(out, m.publish_time_ns);
  put_bytes(out, m.data);
}

Bytes encode_chunk_index(const ChunkIndex& c) {
  Bytes b;
  put_u64(b, c.message_start_time_ns);
  put_u64(b, c.message_end_time_ns);
  put_u64(b, c.chunk_start_offset);
  put_u64(b, c.chunk_length);
  put_u16_u64_map(b, c.message_index_offsets);
  put_u64(b, c.message_index_length);
  put_string(b, c.compression);
  put_u64(b, c.compressed_size);
  put_u64(b, c.uncompressed_size);
  return b;
}

Bytes encode_statistics(const Statistics& s) {
  Bytes b;
  put_u64(b, s.message_count);
  put_u16(b, s.schema_count);
  put_u32(b, s.channel_count);
  put_u32(b, s.attachment_count);
  put_u32(b, s.metadata_count);
  put_u32(b, s.chunk_count);
  put_u64(b, s.message_start_time_ns);
  put_u64(b, s.message_end_time_ns);
  put_u16_u64_map(b, s.channel_message_counts);
  return b;
}

bool Cursor::take(std::size_t n, const char* field, const std::uint8_t*& p) {
  if (!error_.empty()) return false;
  if (data_.size() - pos_ < n) {
    error_ = fmt::format("{} record at byte {}: field '{}' at byte {} needs {} bytes, only {} left in the record",
                         record_, base_, field, base_ + kRecordPrefixBytes + pos_, n, data_.size() - pos_);
    return false;
  }
  p = data_.data() + pos_;
  pos_ += n;
  return true;
}

template <class T>
static T get_le(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return static_cast<T>(v);
}

bool Cursor::u8(std::uint8_t& v, const char* field) {
  const std::uint8_t* p;
  if (!take(1, field, p)) return false;
  v = *p;
  return true;
}
bool Cursor::u16(std::uint16_t& v, const char* field) {
  const std::uint8_t* p;
  if (!take(2, field, p)) return false;
  v = get_le<std::uint16_t>(p);
  return true;
}
bool Cursor::u32(std::uint32_t& v, const char* field) {
  const std::uint8_t* p;
  if (!take(4, field, p)) return false;
  v = get_le<std::uint32_t>(p);
  return true;
}
bool Cursor::u64(std::uint64_t& v, const char* field) {
  const std::uint8_t* p;
  if (!take(8, field, p)) return false;
  v = get_le<std::uint64_t>(p);
  return true;
}
bool Cursor::string(std::string& v, const char* field) {
  std::uint32_t n = 0;
  const std::uint8_t* p;
  if (!u32(n, field) || !take(n, field, p)) return false;
  v.assign(reinterpret_cast<const char*>(p), n);
  return true;
}
bool Cursor::bytes_u32(std::vector<std::uint8_t>& v, const char* field) {
  std::uint32_t n = 0;
  const std::uint8_t* p;
  if (!u32(n, field) || !take(n, field, p)) return false;
  v.assign(p, p + n);
  return true;
}
bool Cursor::bytes_u64(std::span<const std::uint8_t>& v, const char* field) {
  std::uint64_t n = 0;
  const std::uint8_t* p;
  if (!u64(n, field)) return false;
  if (n > std::numeric_limits<std::size_t>::max() || !take(static_cast<std::size_t>(n), field, p)) return false;
  v = {p, static_cast<std::size_t>(n)};
  return true;
}
bool Cursor::string_map(std::map<std::string, std::string>& v, const char* field) {
  std::uint32_t n = 0;
  const std::uint8_t* p;
  if (!u32(n, field) || !take(n, field, p)) return false;
  Cursor inner({p, n}, record_, base_ + (p - data_.data()));
  while (inner.pos() < n) {
    std::string k, val;
    if (!inner.string(k, field) || !inner.string(val, field)) {
      error_ = inner.error();
      return false;
    }
    v[k] = val;
  }
  return true;
}
bool Cursor::u16_u64_map(std::map<std::uint16_t, std::uint64_t>& v, const char* field) {
  std::uint32_t n = 0;
  const std::uint8_t* p;
  if (!u32(n, field) || !take(n, field, p)) return false;
  if (n % 10 != 0) {
    error_ = fmt::format("{} record at byte {}: field '{}' is {} bytes, not a multiple of 10", record_, base_,
                         field, n);
    return false;
  }
  for (std::uint32_t i = 0; i < n; i += 10) v[get_le<std::uint16_t>(p + i)] = get_le<std::uint64_t>(p + i + 2);
  return true;
}

std::string parse_header(std::span<const std::uint8_t> c, std::uint64_t off, Header& h) {
  Cursor cur(c, "Header", off);
  cur.string(h.profile, "profile") && cur.string(h.library, "library");
  return cur.error();
}

std::string parse_schema(std::span<const std::uint8_t> c, std::uint64_t off, Schema& s) {
  Cursor cur(c, "Schema", off);
  cur.u16(s.id, "id") && cur.string(s.name, "name") && cur.string(s.encoding, "encoding") &&
      cur.bytes_u32(s.data, "data");
  return cur.error();
}

std::string parse_channel(std::span<const std::uint8_t> c, std::uint64_t off, Channel& ch) {
  Cursor cur(c, "Channel", off);
  cur.u16(ch.id, "id") && cur.u16(ch.schema_id, "schema_id") && cur.string(ch.topic, "topic") &&
      cur.string(ch.message_encoding, "message_encoding") && cur.string_map(ch.metadata, "metadata");
  return cur.error();
}

std::string parse_message(std::span<const std::uint8_t> c, std::uint64_t off, Message& m) {
  Cursor cur(c, "Message", off);
  if (cur.u16(m.channel_id, "channel_id") && cur.u32(m.sequence, "sequence") &&
      cur.u64(m.log_time_ns, "log_time") && cur.u64(m.publish_time_ns, "publish_time"))
    m.data = cur.rest();
  return cur.error();
}

std::string parse_chunk_index(std::span<const std::uint8_t> c, std::uint64_t off, ChunkIndex& ci) {
  Cursor cur(c, "ChunkIndex", off);
  cur.u64(ci.message_start_time_ns, "message_start_time") && cur.u64(ci.message_end_time_ns, "message_end_time") &&
      cur.u64(ci.chunk_start_offset, "chunk_start_offset") && cur.u64(ci.chunk_length, "chunk_length") &&
      cur.u16_u64_map(ci.message_index_offsets, "message_index_offsets") &&
      cur.u64(ci.message_index_length, "message_index_length") && cur.string(ci.compression, "compression") &&
      cur.u64(ci.compressed_size, "compressed_size") && cur.u64(ci.uncompressed_size, "uncompressed_size");
  return cur.error();
}

std::string parse_statistics(std::span<const std::uint8_t> c, std::uint64_t off, Statistics& s) {
  Cursor cur(c, "Statistics", off);
  cur.u64(s.message_count, "message_count") && cur.u16(s.schema_count, "schema_count") &&
      cur.u32(s.channel_count, "channel_count") && cur.u32(s.attachment_count, "attachment_count") &&
      cur.u32(s.metadata_count, "metadata_count") && cur.u32(s.chunk_count, "chunk_count") &&
      cur.u64(s.message_start_time_ns, "message_start_time") && cur.u64(s.message_end_time_ns, "message_end_time") &&
      cur.u16_u64_map(s.channel_message_counts, "channel_message_counts");
  return cur.error();
}

std::string parse_chunk_header(std::span<const std::uint8_t> c, std::uint64_t content_length, std::uint64_t off,
                               ChunkHeader& h) {
  Cursor cur(c, "Chunk", off);
  if (!(cur.u64(h.message_start_time_ns, "message_start_time") && cur.u64(h.message_end_time_ns, "message_end_time") &&
        cur.u64(h.uncompressed_size, "uncompressed_size") && cur.u32(h.uncompressed_crc, "uncompressed_crc") &&
        cur.string(h.compression, "compression") && cur.u64(h.records_size, "records")))
    return cur.error();
  h.records_offset_in_content = cur.pos();
  if (h.records_size != content_length - cur.pos())
    return fmt::format("Chunk record at byte {}: field 'records' claims {} bytes but the record holds {}", off,
                       h.records_size, content_length - cur.pos());
  return "";
}

std::uint32_t crc32_of(std::span<const std::uint8_t> data, std::uint32_t crc) {
  // zlib's crc32 takes uInt lengths: feed it in pieces.
  const std::uint8_t* p = data.data();
  std::size_t left = data.size();
  uLong c = crc;
  while (left > 0) {
    auto n = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    c = ::crc32(c, p, n);
    p += n;
    left -= n;
  }
  return static_cast<std::uint32_t>(c);
}

}  // namespace swarm::mcap::detail
