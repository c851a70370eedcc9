#include "swarm/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "compression.hpp"
#include "record_codec.hpp"
#include "swarm/core/error.hpp"

namespace swarm::mcap {

using detail::Bytes;

struct Writer::Impl {
  std::string path;
  WriterOptions options;
  int fd = -1;
  std::uint64_t offset = 0;      // bytes in the file
  std::uint32_t data_crc = 0;    // of everything before DataEnd, leading magic included
  bool closed = false;

  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<ChunkIndex> chunk_indexes;
  Statistics stats;

  // The chunk being filled.
  Bytes chunk_records;
  std::map<std::uint16_t, Bytes> chunk_index_entries;  // channel -> (log_time, offset) pairs
  std::uint64_t chunk_start_ns = 0, chunk_end_ns = 0;
  std::uint64_t chunk_messages = 0;
  Bytes compressed, scratch;

  void write_bytes(std::span<const std::uint8_t> b, bool in_data_section) {
    const std::uint8_t* p = b.data();
    std::size_t left = b.size();
    while (left > 0) {
      ssize_t n = ::write(fd, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw Error(fmt::format("{}: write failed at byte {}: {}", path, offset, std::strerror(errno)));
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    if (in_data_section) data_crc = detail::crc32_of(b, data_crc);
    offset += b.size();
  }

  void write_record(Opcode op, const Bytes& content) {
    scratch.clear();
    detail::put_record(scratch, op, content);
    write_bytes(scratch, true);
  }

  void flush_chunk() {
    if (chunk_messages == 0) return;
    std::string why = detail::compress(options.compression, options.compression_level, chunk_records, compressed);
    if (!why.empty()) throw Error(fmt::format("{}: {}", path, why));
    Bytes rec;
    rec.reserve(compressed.size() + 64);
    std::string_view cname = chunk_name(options.compression);
    detail::put_u8(rec, static_cast<std::uint8_t>(Opcode::chunk));
    detail::put_u64(rec, 8 + 8 + 8 + 4 + 4 + cname.size() + 8 + compressed.size());
    detail::put_u64(rec, chunk_start_ns);
    detail::put_u64(rec, chunk_end_ns);
    detail::put_u64(rec, chunk_records.size());
    detail::put_u32(rec, detail::crc32_of(chunk_records));
    detail::put_string(rec, cname);
    detail::put_u64(rec, compressed.size());
    detail::put_bytes(rec, compressed);

    ChunkIndex ci;
    ci.message_start_time_ns = chunk_start_ns;
    ci.message_end_time_ns = chunk_end_ns;
    ci.chunk_start_offset = offset;
    ci.chunk_length = rec.size();
    ci.compression = std::string(cname);
    ci.compressed_size = compressed.size();
    ci.uncompressed_size = chunk_records.size();
    // The MessageIndex records follow the chunk in one write, so the chunk and its index
    // reach the file together.
    std::uint64_t at = offset + rec.size();
    for (const auto& [channel, entries] : chunk_index_entries) {
      std::size_t before = rec.size();
      detail::put_u8(rec, static_cast<std::uint8_t>(Opcode::message_index));
      detail::put_u64(rec, 2 + 4 + entries.size());
      detail::put_u16(rec, channel);
      detail::put_u32(rec, static_cast<std::uint32_t>(entries.size()));
      detail::put_bytes(rec, entries);
      ci.message_index_offsets[channel] = at;
      at += rec.size() - before;
    }
    ci.message_index_length = at - (offset + ci.chunk_length);
    write_bytes(rec, true);
    if (options.fsync_chunks && ::fsync(fd) != 0)
      throw Error(fmt::format("{}: fsync failed: {}", path, std::strerror(errno)));
    chunk_indexes.push_back(std::move(ci));
    ++stats.chunk_count;
    chunk_records.clear();
    chunk_index_entries.clear();
    chunk_messages = 0;
  }

  void finish() {
    flush_chunk();
    Bytes end;
    detail::put_u32(end, data_crc);
    write_record(Opcode::data_end, end);

    const std::uint64_t summary_start = offset;
    std::uint32_t summary_crc = 0;
    Bytes summary;
    struct Group {
      Opcode op;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Opcode op, const std::vector<Bytes>& contents) {
      if (contents.empty()) return;
      std::uint64_t start = summary_start + summary.size();
      for (const auto& c : contents) detail::put_record(summary, op, c);
      groups.push_back({op, start, summary_start + summary.size() - start});
    };
    std::vector<Bytes> contents;
    for (const auto& s : schemas) contents.push_back(detail::encode_schema(s));
    group(Opcode::schema, contents);
    contents.clear();
    for (const auto& c : channels) contents.push_back(detail::encode_channel(c));
    group(Opcode::channel, contents);
    contents.clear();
    for (const auto& c : chunk_indexes) contents.push_back(detail::encode_chunk_index(c));
    group(Opcode::chunk_index, contents);
    stats.schema_count = static_cast<std::uint16_t>(schemas.size());
    stats.channel_count = static_cast<std::uint32_t>(channels.size());
    group(Opcode::statistics, {detail::encode_statistics(stats)});

    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& g : groups) {
      Bytes so;
      detail::put_u8(so, static_cast<std::uint8_t>(g.op));
      detail::put_u64(so, g.start);
      detail::put_u64(so, g.length);
      detail::put_record(summary, Opcode::summary_offset, so);
    }
    // Footer: its CRC covers the summary and the footer up to (not including) the CRC.
    detail::put_u8(summary, static_cast<std::uint8_t>(Opcode::footer));
    detail::put_u64(summary, 8 + 8 + 4);
    detail::put_u64(summary, summary_start);
    detail::put_u64(summary, summary_offset_start);
    summary_crc = detail::crc32_of(summary);
    detail::put_u32(summary, summary_crc);
    detail::put_bytes(summary, kMagic);
    write_bytes(summary, false);
    if (::fsync(fd) != 0) throw Error(fmt::format("{}: fsync failed: {}", path, std::strerror(errno)));
  }
};

Writer::Writer(std::string path, WriterOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->path = std::move(path);
  impl_->options = std::move(options);
  impl_->fd = ::open(impl_->path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (impl_->fd < 0) throw Error(fmt::format("{}: cannot create: {}", impl_->path, std::strerror(errno)));
  Bytes start(kMagic.begin(), kMagic.end());
  detail::put_record(start, Opcode::header, detail::encode_header({impl_->options.profile, impl_->options.library}));
  impl_->write_bytes(start, true);
}

Writer::~Writer() {
  try {
    close();
  } catch (const Error&) {
    // Destructors do not throw; call close() to see the error.
  }
  if (impl_->fd >= 0) ::close(impl_->fd);
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding,
                                 std::span<const std::uint8_t> data) {
  Schema s{static_cast<std::uint16_t>(impl_->schemas.size() + 1), std::string(name), std::string(encoding),
           {data.begin(), data.end()}};
  impl_->write_record(Opcode::schema, detail::encode_schema(s));
  impl_->schemas.push_back(std::move(s));
  return impl_->schemas.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (impl_->channels.size() >= 0xFFFF) throw Error(impl_->path + ": more than 65535 channels");
  Channel c{static_cast<std::uint16_t>(impl_->channels.size() + 1), schema_id, std::string(topic),
            std::string(message_encoding), metadata};
  impl_->write_record(Opcode::channel, detail::encode_channel(c));
  impl_->channels.push_back(std::move(c));
  return impl_->channels.back().id;
}

void Writer::write(const Message& m) {
  auto& d = *impl_;
  if (d.closed) throw Error(d.path + ": write after close");
  if (m.channel_id == 0 || m.channel_id > d.channels.size())
    throw Error(fmt::format("{}: message on unknown channel {}", d.path, m.channel_id));
  if (d.chunk_messages == 0) {
    d.chunk_start_ns = d.chunk_end_ns = m.log_time_ns;
  } else {
    d.chunk_start_ns = std::min(d.chunk_start_ns, m.log_time_ns);
    d.chunk_end_ns = std::max(d.chunk_end_ns, m.log_time_ns);
  }
  auto& idx = d.chunk_index_entries[m.channel_id];
  detail::put_u64(idx, m.log_time_ns);
  detail::put_u64(idx, d.chunk_records.size());
  detail::encode_message_into(d.chunk_records, m);
  ++d.chunk_messages;
  if (d.stats.message_count == 0) {
    d.stats.message_start_time_ns = d.stats.message_end_time_ns = m.log_time_ns;
  } else {
    d.stats.message_start_time_ns = std::min(d.stats.message_start_time_ns, m.log_time_ns);
    d.stats.message_end_time_ns = std::max(d.stats.message_end_time_ns, m.log_time_ns);
  }
  ++d.stats.message_count;
  ++d.stats.channel_message_counts[m.channel_id];
  if (d.chunk_records.size() >= d.options.chunk_size_bytes) d.flush_chunk();
}

void Writer::flush() {
  if (!impl_->closed) impl_->flush_chunk();
}

void Writer::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  impl_->finish();
  if (::close(impl_->fd) != 0) {
    impl_->fd = -1;
    throw Error(fmt::format("{}: close failed: {}", impl_->path, std::strerror(errno)));
  }
  impl_->fd = -1;
}

const std::string& Writer::path() const { return impl_->path; }
std::uint64_t Writer::size_bytes() const { return impl_->offset + impl_->chunk_records.size(); }
std::uint64_t Writer::message_count() const { return impl_->stats.message_count; }
std::uint64_t Writer::pending_bytes() const { return impl_->chunk_records.size(); }

}  // namespace swarm::mcap
