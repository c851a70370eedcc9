#include "swarm/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>

#include "compression.hpp"
#include "record_codec.hpp"
#include "swarm/core/error.hpp"

namespace swarm::mcap {

using detail::Bytes;

namespace {

constexpr std::uint64_t kFooterRecordBytes = kRecordPrefixBytes + 8 + 8 + 4;

// Something the reader iterates: a chunk, or a message outside any chunk.
struct Entry {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;  // the whole record
  std::uint64_t start_ns = 0, end_ns = 0;
  bool chunk = true;
};

}  // namespace

struct Reader::Impl {
  std::string path;
  int fd = -1;
  std::uint64_t size = 0;
  Header header;
  bool has_summary = false;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<Entry> entries;
  std::optional<Statistics> statistics;
  ReadStatus status;
  std::uint64_t data_start = 0;

  // Reads exactly n bytes at `at` (the caller checked the range); "" or the error.
  std::string read_at(std::uint64_t at, std::size_t n, Bytes& out) const {
    out.resize(n);
    std::size_t done = 0;
    while (done < n) {
      ssize_t r = ::pread(fd, out.data() + done, n - done, static_cast<off_t>(at + done));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return fmt::format("{}: read failed at byte {}: {}", path, at + done, std::strerror(errno));
      if (r == 0) return fmt::format("{}: file shrank while reading (byte {})", path, at + done);
      done += static_cast<std::size_t>(r);
    }
    return "";
  }

  void stop(bool truncated, std::uint64_t at, std::string why) {
    status.ok = false;
    status.truncated = truncated;
    status.stop_offset = at;
    status.message = std::move(why);
  }

  // Parses a Schema (Channel) record and adds it to the table; "" or why it is bad. A second
  // definition of an id must repeat the first.
  std::string learn_schema(std::span<const std::uint8_t> content, std::uint64_t at) {
    Schema s;
    if (auto why = detail::parse_schema(content, at, s); !why.empty()) return why;
    if (s.id == 0) return "";  // invalid by the spec: ignored
    auto [it, inserted] = schemas.emplace(s.id, s);
    if (!inserted && !(it->second == s))
      return fmt::format("Schema record at byte {}: id {} redefined differently", at, s.id);
    return "";
  }
  std::string learn_channel(std::span<const std::uint8_t> content, std::uint64_t at) {
    Channel c;
    if (auto why = detail::parse_channel(content, at, c); !why.empty()) return why;
    auto [it, inserted] = channels.emplace(c.id, c);
    if (!inserted && !(it->second == c))
      return fmt::format("Channel record at byte {}: id {} redefined differently", at, c.id);
    return "";
  }

  bool read_summary();
  void scan();
  class MessagePass;
};

bool Reader::Impl::read_summary() {
  if (size < data_start + kFooterRecordBytes + kMagic.size()) return false;
  Bytes tail;
  const std::uint64_t footer_at = size - kMagic.size() - kFooterRecordBytes;
  if (!read_at(footer_at, kFooterRecordBytes + kMagic.size(), tail).empty()) return false;
  if (!std::equal(kMagic.begin(), kMagic.end(), tail.begin() + kFooterRecordBytes)) return false;
  if (tail[0] != static_cast<std::uint8_t>(Opcode::footer) || detail::get_u64(&tail[1]) != 20) return false;
  const std::uint64_t summary_start = detail::get_u64(&tail[9]);
  const std::uint64_t summary_offset_start = detail::get_u64(&tail[17]);
  std::uint32_t crc = 0;
  for (int i = 0; i < 4; ++i) crc |= static_cast<std::uint32_t>(tail[25 + i]) << (8 * i);
  if (summary_start == 0) return false;  // closed, but without a summary: scan
  const std::string where = fmt::format("{}: Footer at byte {}", path, footer_at);
  if (summary_start < data_start || summary_start > footer_at ||
      (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_at))) {
    status.message = fmt::format("{}: summary_start {} / summary_offset_start {} outside the file's records; "
                                 "scanned the data section instead", where, summary_start, summary_offset_start);
    return false;
  }
  Bytes summary;
  if (!read_at(summary_start, static_cast<std::size_t>(footer_at + kFooterRecordBytes - 4 - summary_start), summary)
           .empty())
    return false;
  if (crc != 0 && detail::crc32_of(summary) != crc) {
    status.message = fmt::format("{}: summary_crc 0x{:08x} does not match the summary (0x{:08x}); scanned the data "
                                 "section instead", where, crc, detail::crc32_of(summary));
    return false;
  }
  const std::uint64_t end = (summary_offset_start ? summary_offset_start : footer_at) - summary_start;
  std::uint64_t pos = 0;
  while (pos < end) {
    const std::uint64_t at = summary_start + pos;
    if (end - pos < kRecordPrefixBytes || detail::get_u64(&summary[pos + 1]) > end - pos - kRecordPrefixBytes) {
      status.message = fmt::format("{}: summary record at byte {} runs past the summary; scanned instead", path, at);
      return false;
    }
    const auto op = summary[pos];
    const auto len = detail::get_u64(&summary[pos + 1]);
    std::span<const std::uint8_t> content(summary.data() + pos + kRecordPrefixBytes, static_cast<std::size_t>(len));
    std::string why;
    if (op == static_cast<std::uint8_t>(Opcode::schema)) {
      why = learn_schema(content, at);
    } else if (op == static_cast<std::uint8_t>(Opcode::channel)) {
      why = learn_channel(content, at);
    } else if (op == static_cast<std::uint8_t>(Opcode::chunk_index)) {
      ChunkIndex ci;
      why = detail::parse_chunk_index(content, at, ci);
      if (why.empty() && (ci.chunk_start_offset < data_start || ci.chunk_length < kRecordPrefixBytes ||
                          ci.chunk_start_offset + ci.chunk_length > summary_start))
        why = fmt::format("ChunkIndex record at byte {}: chunk at byte {} (length {}) is outside the data section",
                          at, ci.chunk_start_offset, ci.chunk_length);
      if (why.empty()) chunk_indexes.push_back(std::move(ci));
    } else if (op == static_cast<std::uint8_t>(Opcode::statistics)) {
      Statistics s;
      why = detail::parse_statistics(content, at, s);
      if (why.empty()) statistics = std::move(s);
    }
    if (!why.empty()) {
      status.message = fmt::format("{}: {}; scanned the data section instead", path, why);
      schemas.clear();
      channels.clear();
      chunk_indexes.clear();
      statistics.reset();
      return false;
    }
    pos += kRecordPrefixBytes + len;
  }
  // A summary without chunk indexes but with messages: they are outside chunks; scan.
  if (chunk_indexes.empty() && (!statistics || statistics->message_count > 0)) return false;
  for (const auto& ci : chunk_indexes)
    entries.push_back({ci.chunk_start_offset, ci.chunk_length, ci.message_start_time_ns, ci.message_end_time_ns, true});
  has_summary = true;
  return true;
}

void Reader::Impl::scan() {
  // Forget a partial summary: the data section is the truth.
  has_summary = false;
  chunk_indexes.clear();
  entries.clear();
  std::uint64_t pos = data_start;
  Bytes buf;
  while (true) {
    if (pos == size) {
      stop(true, pos, fmt::format("{}: truncated: the file ends at byte {} without a DataEnd record or Footer "
                                  "(the recording was not closed)", path, pos));
      return;
    }
    if (size - pos < kRecordPrefixBytes) {
      stop(true, pos, fmt::format("{}: truncated: the record at byte {} is cut off inside its opcode and length "
                                  "({} of 9 bytes; the file ends at byte {})", path, pos, size - pos, size));
      return;
    }
    if (auto e = read_at(pos, kRecordPrefixBytes, buf); !e.empty()) return stop(false, pos, e);
    const std::uint8_t op = buf[0];
    const std::uint64_t len = detail::get_u64(&buf[1]);
    if (len > size - pos - kRecordPrefixBytes) {
      stop(true, pos, fmt::format("{}: truncated: the {} record at byte {} needs {} bytes but the file ends at byte "
                                  "{} ({} bytes short)", path, opcode_name(op), pos, kRecordPrefixBytes + len, size,
                                  pos + kRecordPrefixBytes + len - size));
      return;
    }
    const std::uint64_t content_at = pos + kRecordPrefixBytes;
    std::string why;
    switch (static_cast<Opcode>(op)) {
      case Opcode::schema:
        if (why = read_at(content_at, static_cast<std::size_t>(len), buf); why.empty()) why = learn_schema(buf, pos);
        break;
      case Opcode::channel:
        if (why = read_at(content_at, static_cast<std::size_t>(len), buf); why.empty()) why = learn_channel(buf, pos);
        break;
      case Opcode::message: {
        Message m;
        if (why = read_at(content_at, static_cast<std::size_t>(std::min<std::uint64_t>(len, 22)), buf); why.empty())
          why = detail::parse_message(buf, pos, m);
        if (why.empty()) entries.push_back({pos, kRecordPrefixBytes + len, m.log_time_ns, m.log_time_ns, false});
        break;
      }
      case Opcode::chunk: {
        detail::ChunkHeader h;
        if (why = read_at(content_at, static_cast<std::size_t>(std::min<std::uint64_t>(len, 512)), buf); why.empty())
          why = detail::parse_chunk_header(buf, len, pos, h);
        if (why.empty()) {
          ChunkIndex ci;
          ci.message_start_time_ns = h.message_start_time_ns;
          ci.message_end_time_ns = h.message_end_time_ns;
          ci.chunk_start_offset = pos;
          ci.chunk_length = kRecordPrefixBytes + len;
          ci.compression = h.compression;
          ci.compressed_size = h.records_size;
          ci.uncompressed_size = h.uncompressed_size;
          chunk_indexes.push_back(ci);
          entries.push_back({pos, ci.chunk_length, ci.message_start_time_ns, ci.message_end_time_ns, true});
        }
        break;
      }
      case Opcode::data_end:
        // The data section is complete; the summary after it was missing or unusable.
        if (status.message.empty() && size > content_at + len)
          status.message = fmt::format("{}: no usable Footer; read the data section up to its DataEnd at byte {}",
                                       path, pos);
        status.stop_offset = content_at + len;
        return;
      case Opcode::header:
      case Opcode::footer:
        why = fmt::format("{} record at byte {} inside the data section", opcode_name(op), pos);
        break;
      default:
        break;  // MessageIndex, attachments, metadata and unknown records are skipped
    }
    if (!why.empty()) {
      stop(false, pos, fmt::format("{}: {}", path, why));
      return;
    }
    pos = content_at + len;
  }
}

Reader::Reader(std::string path) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.path = std::move(path);
  d.fd = ::open(d.path.c_str(), O_RDONLY | O_CLOEXEC);
  if (d.fd < 0) throw Error(fmt::format("{}: cannot open: {}", d.path, std::strerror(errno)));
  struct stat st {};
  if (::fstat(d.fd, &st) != 0 || !S_ISREG(st.st_mode)) throw Error(d.path + ": not a regular file");
  d.size = static_cast<std::uint64_t>(st.st_size);
  Bytes buf;
  const std::size_t head = static_cast<std::size_t>(std::min<std::uint64_t>(d.size, kMagic.size()));
  if (auto e = d.read_at(0, head, buf); !e.empty()) throw Error(e);
  if (!std::equal(buf.begin(), buf.end(), kMagic.begin())) {
    std::string shown;
    for (auto b : buf) shown += fmt::format("{:02x} ", b);
    throw Error(fmt::format("{}: not an MCAP file: it starts with {}instead of the MCAP magic 89 4d 43 41 50 30 0d 0a",
                            d.path, shown));
  }
  if (d.size < kMagic.size())
    throw Error(fmt::format("{}: truncated MCAP file: only {} of the 8 magic bytes", d.path, d.size));
  d.data_start = kMagic.size();
  // The Header record.
  if (d.size - kMagic.size() < kRecordPrefixBytes) {
    d.stop(true, kMagic.size(), fmt::format("{}: truncated: the file ends at byte {} inside the Header record",
                                            d.path, d.size));
    return;
  }
  if (auto e = d.read_at(kMagic.size(), kRecordPrefixBytes, buf); !e.empty()) throw Error(e);
  if (buf[0] != static_cast<std::uint8_t>(Opcode::header))
    throw Error(fmt::format("{}: byte 8: expected a Header record (opcode 0x01), found {}", d.path,
                            opcode_name(buf[0])));
  const std::uint64_t len = detail::get_u64(&buf[1]);
  if (len > d.size - kMagic.size() - kRecordPrefixBytes) {
    d.stop(true, kMagic.size(), fmt::format("{}: truncated: the Header record at byte 8 needs {} bytes, the file "
                                            "ends at byte {}", d.path, kRecordPrefixBytes + len, d.size));
    return;
  }
  if (auto e = d.read_at(kMagic.size() + kRecordPrefixBytes, static_cast<std::size_t>(len), buf); !e.empty())
    throw Error(e);
  if (auto e = detail::parse_header(buf, kMagic.size(), d.header); !e.empty()) throw Error(d.path + ": " + e);
  d.data_start = kMagic.size() + kRecordPrefixBytes + len;
  if (!d.read_summary()) {
    std::string note = d.status.message;
    d.scan();
    if (!note.empty()) d.status.message = d.status.message.empty() ? note : note + "; " + d.status.message;
  }
}

Reader::~Reader() {
  if (impl_->fd >= 0) ::close(impl_->fd);
}

const std::string& Reader::path() const { return impl_->path; }
std::uint64_t Reader::file_size() const { return impl_->size; }
const Header& Reader::header() const { return impl_->header; }
bool Reader::has_summary() const { return impl_->has_summary; }
const std::map<std::uint16_t, Schema>& Reader::schemas() const { return impl_->schemas; }
const std::map<std::uint16_t, Channel>& Reader::channels() const { return impl_->channels; }
const std::vector<ChunkIndex>& Reader::chunk_indexes() const { return impl_->chunk_indexes; }
const std::optional<Statistics>& Reader::statistics() const { return impl_->statistics; }
const ReadStatus& Reader::index_status() const { return impl_->status; }

// One read_messages() call: reads the entries (chunks, messages outside chunks) in turn and
// yields their messages. In log-time order, messages of chunks whose time ranges overlap are
// merged before they are yielded: `pending_` holds them, `kept_` the decompressed bytes they
// point into (a deque: its elements do not move as it grows).
class Reader::Impl::MessagePass {
 public:
  MessagePass(Impl& d, ReadOrder order, const std::function<bool(const MessageView&)>& on_message, OnBadChunk on_bad)
      : d_(d), order_(order), on_bad_(on_bad), on_message_(on_message) {}

  ReadStatus run(const std::vector<Entry>& entries) {
    for (const auto& e : entries) {
      if (stopped_) break;
      if (order_ == ReadOrder::log_time && !pending_.empty() && e.start_ns > group_end_ns_) flush_pending();
      if (stopped_) break;
      if (read_entry(e)) continue;
      // A corrupt chunk that lies whole inside the file is passed over; anything else stops.
      if (e.chunk && on_bad_ == OnBadChunk::skip && e.offset + e.length <= d_.size) {
        auto why = error_why_;  // without the place, which the record has on its own
        if (const auto place = fmt::format("Chunk at byte {}: ", e.offset); why.starts_with(place)) why.erase(0, place.size());
        result_.skipped.push_back({e.offset, e.start_ns, e.end_ns, std::move(why)});
        continue;
      }
      fail(error_at_, error_why_);
      break;
    }
    if (!pending_.empty()) flush_pending();
    if (result_.ok && !stopped_ && !d_.status.ok) {
      result_.ok = false;
      result_.truncated = d_.status.truncated;
      result_.stop_offset = d_.status.stop_offset;
      result_.message = d_.status.message;
    } else if (result_.ok && !d_.status.message.empty()) {
      result_.message = d_.status.message;  // a note (e.g. an unusable summary), not an error
    }
    if (!result_.skipped.empty()) {
      const auto& first = result_.skipped.front();
      double lost_s = 0;
      for (const auto& k : result_.skipped) lost_s += static_cast<double>(k.end_ns - std::min(k.start_ns, k.end_ns)) * 1e-9;
      const auto note = fmt::format("{}: {} corrupt chunk(s) skipped, their messages lost ({:.3f} s of log time); the "
                                    "first at byte {}: {}",
                                    d_.path, result_.skipped.size(), lost_s, first.offset, first.why);
      result_.message = result_.message.empty() ? note : note + "; and " + result_.message;
      result_.ok = false;
    }
    return result_;
  }

 private:
  struct Pending {
    const Channel* channel;
    Message message;
  };

  void yield(const Channel& c, const Message& m) {
    auto s = d_.schemas.find(c.schema_id);
    ++result_.messages;
    if (!on_message_(MessageView{c, s == d_.schemas.end() ? nullptr : &s->second, m})) stopped_ = true;
  }

  void flush_pending() {
    std::stable_sort(pending_.begin(), pending_.end(),
                     [](const Pending& a, const Pending& b) { return a.message.log_time_ns < b.message.log_time_ns; });
    for (const auto& p : pending_) {
      if (stopped_) break;
      yield(*p.channel, p.message);
    }
    pending_.clear();
    kept_.clear();
  }

  void fail(std::uint64_t at, const std::string& why) {
    result_.ok = false;
    result_.stop_offset = at;
    result_.message = fmt::format("{}: {}", d_.path, why);
  }

  // Keeps what went wrong in the entry being read, for run() to skip it or stop; false.
  bool error(std::uint64_t at, std::string why) {
    error_at_ = at;
    error_why_ = std::move(why);
    return false;
  }

  // One record (a Message, or a Schema/Channel inside a chunk); false on error.
  bool handle(std::uint8_t op, std::span<const std::uint8_t> content, std::uint64_t at, const std::string& where) {
    std::string why;
    if (op == static_cast<std::uint8_t>(Opcode::message)) {
      Message m;
      why = detail::parse_message(content, at, m);
      if (why.empty()) {
        auto c = d_.channels.find(m.channel_id);
        if (c == d_.channels.end())
          why = fmt::format("Message{} refers to channel {}, which no Channel record defines", where, m.channel_id);
        else if (order_ == ReadOrder::file)
          yield(c->second, m);
        else
          pending_.push_back({&c->second, m});
      }
    } else if (op == static_cast<std::uint8_t>(Opcode::schema)) {
      why = d_.learn_schema(content, at);
    } else if (op == static_cast<std::uint8_t>(Opcode::channel)) {
      why = d_.learn_channel(content, at);
    }
    if (!why.empty()) return error(at, why);
    return true;
  }

  // Reads entry `e` and handles what it holds; false ends the pass (the error is recorded).
  bool read_entry(const Entry& e) {
    if (auto why = d_.read_at(e.offset, static_cast<std::size_t>(e.length), record_); !why.empty()) return error(e.offset, why);
    if (record_[0] != static_cast<std::uint8_t>(e.chunk ? Opcode::chunk : Opcode::message) ||
        detail::get_u64(&record_[1]) != e.length - kRecordPrefixBytes) {
      return error(e.offset, fmt::format("byte {}: expected a {} record of {} bytes (as the index says), found {}",
                                         e.offset, e.chunk ? "Chunk" : "Message", e.length, opcode_name(record_[0])));
    }
    std::span<const std::uint8_t> content(record_.data() + kRecordPrefixBytes, record_.size() - kRecordPrefixBytes);
    if (e.chunk) {
      if (!read_chunk(e.offset, content)) return false;
      ++result_.chunks;
    } else {
      if (order_ == ReadOrder::log_time) {
        kept_.push_back(record_);
        content = {kept_.back().data() + kRecordPrefixBytes, content.size()};
      }
      if (!handle(record_[0], content, e.offset, "")) return false;
    }
    group_end_ns_ = std::max(group_end_ns_, e.end_ns);
    return true;
  }

  // The Chunk record at byte `at` (its content): decompressed, checked, its records handled.
  bool read_chunk(std::uint64_t at, std::span<const std::uint8_t> content) {
    detail::ChunkHeader h;
    if (auto why = detail::parse_chunk_header(content, content.size(), at, h); !why.empty()) return error(at, why);
    auto compressed = content.subspan(static_cast<std::size_t>(h.records_offset_in_content));
    if (auto why = detail::decompress(h.compression, compressed, h.uncompressed_size, records_); !why.empty())
      return error(at, fmt::format("Chunk at byte {}: {}", at, why));
    if (h.uncompressed_crc != 0) {
      auto crc = detail::crc32_of(records_);
      if (crc != h.uncompressed_crc)
        return error(at, fmt::format("Chunk at byte {}: uncompressed_crc is 0x{:08x} but the records' CRC32 is 0x{:08x} "
                                     "(the chunk is corrupt)",
                                     at, h.uncompressed_crc, crc));
    }
    const Bytes* inner = &records_;
    if (order_ == ReadOrder::log_time) {
      kept_.push_back(std::move(records_));
      inner = &kept_.back();
      records_ = {};
    }
    const std::size_t pending_before = pending_.size();
    if (read_chunk_records(at, *inner)) return true;
    pending_.resize(pending_before);  // nothing of a chunk that does not decode
    return false;
  }

  // The uncompressed records of the Chunk at byte `at`; false on the first bad one.
  bool read_chunk_records(std::uint64_t at, const Bytes& inner) {
    const std::string where = fmt::format(" in the Chunk at byte {}", at);
    std::uint64_t pos = 0;
    while (pos < inner.size() && !stopped_) {
      if (inner.size() - pos < kRecordPrefixBytes ||
          detail::get_u64(inner.data() + pos + 1) > inner.size() - pos - kRecordPrefixBytes) {
        return error(at, fmt::format("Chunk at byte {}: the record at byte {} of its uncompressed records runs past "
                                     "their end ({} bytes)",
                                     at, pos, inner.size()));
      }
      const auto op = inner[pos];
      const auto len = detail::get_u64(inner.data() + pos + 1);
      if (!handle(op, {inner.data() + pos + kRecordPrefixBytes, static_cast<std::size_t>(len)}, at, where)) return false;
      pos += kRecordPrefixBytes + len;
    }
    return true;
  }

  Impl& d_;
  const ReadOrder order_;
  const OnBadChunk on_bad_;
  const std::function<bool(const MessageView&)>& on_message_;
  ReadStatus result_;
  std::uint64_t error_at_ = 0;  // the last error() of the entry being read
  std::string error_why_;
  bool stopped_ = false;
  std::vector<Pending> pending_;
  std::deque<Bytes> kept_;
  std::uint64_t group_end_ns_ = 0;
  Bytes record_, records_;  // reused between entries
};

std::string describe(const SkippedChunk& c) {
  return fmt::format("chunk at byte {}, log time {:.6f} to {:.6f} s: {}", c.offset, static_cast<double>(c.start_ns) * 1e-9,
                     static_cast<double>(c.end_ns) * 1e-9, c.why);
}

ReadStatus Reader::read_messages(ReadOrder order, const std::function<bool(const MessageView&)>& on_message,
                                 OnBadChunk on_bad) {
  std::vector<Entry> entries = impl_->entries;
  if (order == ReadOrder::log_time)
    std::stable_sort(entries.begin(), entries.end(),
                     [](const Entry& a, const Entry& b) { return a.start_ns < b.start_ns; });
  return Impl::MessagePass(*impl_, order, on_message, on_bad).run(entries);
}

}  // namespace swarm::mcap
