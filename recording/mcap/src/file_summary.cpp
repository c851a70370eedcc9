#include "swarm/mcap/file_summary.hpp"

#include <fmt/format.h>

#include <ctime>
#include <map>

namespace swarm::mcap {

FileSummary summarize(Reader& reader, bool verify) {
  FileSummary s;
  s.path = reader.path();
  s.size_bytes = reader.file_size();
  s.library = reader.header().library;
  s.has_summary = reader.has_summary();
  std::map<std::uint16_t, std::uint64_t> counts;
  if (reader.has_summary() && reader.statistics() && !verify) {
    const auto& st = *reader.statistics();
    s.messages = st.message_count;
    s.start_ns = st.message_start_time_ns;
    s.end_ns = st.message_end_time_ns;
    s.chunks = st.chunk_count;
    counts = st.channel_message_counts;
    if (!reader.index_status().message.empty()) s.warning = reader.index_status().message;
  } else {
    bool first = true;
    auto status = reader.read_messages(ReadOrder::file, [&](const MessageView& v) {
      ++counts[v.channel.id];
      if (first || v.message.log_time_ns < s.start_ns) s.start_ns = v.message.log_time_ns;
      if (first || v.message.log_time_ns > s.end_ns) s.end_ns = v.message.log_time_ns;
      first = false;
      return true;
    });
    s.messages = status.messages;
    s.chunks = status.chunks + status.skipped.size();
    s.complete = status.ok;
    s.warning = status.message;
    s.verified = true;
    s.bad_chunks = status.skipped;
    if (reader.statistics()) s.summary_messages = reader.statistics()->message_count;
  }
  for (const auto& ci : reader.chunk_indexes()) s.compressions.insert(ci.compression.empty() ? "none" : ci.compression);
  s.duration_s = s.end_ns > s.start_ns ? static_cast<double>(s.end_ns - s.start_ns) * 1e-9 : 0;
  for (const auto& [id, c] : reader.channels()) {
    ChannelSummary cs;
    cs.id = id;
    cs.topic = c.topic;
    if (auto p = c.metadata.find("partition"); p != c.metadata.end()) cs.partition = p->second;
    if (auto q = c.metadata.find("qos"); q != c.metadata.end()) cs.qos = q->second;
    if (auto sc = reader.schemas().find(c.schema_id); sc != reader.schemas().end()) cs.type = sc->second.name;
    cs.messages = counts.count(id) ? counts.at(id) : 0;
    cs.rate_hz = s.duration_s > 0 ? static_cast<double>(cs.messages) / s.duration_s : 0;
    s.channels.push_back(std::move(cs));
  }
  return s;
}

std::string format_utc(std::uint64_t ns) {
  std::time_t secs = static_cast<std::time_t>(ns / 1000000000ull);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:09}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                     tm.tm_hour, tm.tm_min, tm.tm_sec, ns % 1000000000ull);
}

std::string format_summary(const FileSummary& s) {
  std::string out;
  if (!s.complete || !s.warning.empty()) out += fmt::format("warning: {}\n", s.warning);
  out += fmt::format("file:        {}\n", s.path);
  out += fmt::format("size:        {} bytes ({:.2f} MiB)\n", s.size_bytes, static_cast<double>(s.size_bytes) / (1 << 20));
  out += fmt::format("library:     {}\n", s.library);
  out += fmt::format("summary:     {}\n", s.has_summary ? "yes (closed properly)"
                                                     : s.complete ? "no (read by scanning)"
                                                                  : "no (truncated: counts are what survived)");
  std::string comp;
  for (const auto& c : s.compressions) comp += (comp.empty() ? "" : ", ") + c;
  out += fmt::format("compression: {} ({} chunks)\n", comp.empty() ? "-" : comp, s.chunks);
  out += fmt::format("messages:    {}{}\n", s.messages,
                     s.verified && s.summary_messages && s.summary_messages != s.messages
                         ? fmt::format(" readable (the summary says {})", s.summary_messages)
                         : "");
  if (s.verified) {
    if (s.bad_chunks.empty()) out += fmt::format("verify:      every chunk's CRC checks out ({} chunks)\n", s.chunks);
    else out += fmt::format("verify:      {} of {} chunks corrupt, their messages not counted:\n", s.bad_chunks.size(), s.chunks);
    for (const auto& b : s.bad_chunks)
      out += "  " + describe(b) + "\n";
  }
  if (s.messages > 0) {
    out += fmt::format("start:       {} ({:.6f} s)\n", format_utc(s.start_ns), static_cast<double>(s.start_ns) * 1e-9);
    out += fmt::format("end:         {} ({:.6f} s)\n", format_utc(s.end_ns), static_cast<double>(s.end_ns) * 1e-9);
  }
  out += fmt::format("duration:    {:.3f} s\n", s.duration_s);
  out += fmt::format("channels:    {}\n", s.channels.size());
  for (const auto& c : s.channels) {
    std::string topic = c.partition.empty() ? c.topic : fmt::format("{} [{}]", c.topic, c.partition);
    out += fmt::format("  {:>3}  {:<36} {:>9} msgs {:>9.2f} Hz  {}  ({})\n", c.id, topic, c.messages, c.rate_hz,
                       c.type.empty() ? "-" : c.type, c.qos.empty() ? "-" : c.qos);
  }
  return out;
}

}  // namespace swarm::mcap
