#include "swarm/mcap/recorder.hpp"

#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "swarm/core/clock.hpp"
#include "swarm/core/error.hpp"

namespace swarm::mcap {

namespace {

struct Sample {
  std::size_t channel;
  std::uint64_t log_time_ns;
  std::uint64_t publish_time_ns;
  std::vector<std::uint8_t> data;
};

using ChannelDef = dds::TopicChannel;

// What the vendor threads and the writer thread share; owned jointly so that a callback
// that races with the readers' deletion still finds it alive.
struct Shared {
  explicit Shared(std::size_t channels) : received(channels), written(channels), dropped(channels) {}
  std::mutex m;
  std::condition_variable cv;
  std::deque<Sample> queue;
  std::uint64_t queued_bytes = 0;
  std::uint64_t max_queue_bytes = 0;
  bool closing = false;
  std::deque<std::atomic<std::uint64_t>> received, written, dropped;
  std::map<std::string, std::uint64_t> lost;  // under m
};

}  // namespace

struct Recorder::Impl {
  dds::Participant participant;
  RecorderOptions options;
  std::vector<ChannelDef> defs;
  std::shared_ptr<Shared> shared;
  std::vector<dds::RawReader> readers;
  std::thread thread;
  bool stopped = false;

  // Writer-thread state.
  std::unique_ptr<Writer> writer;
  std::vector<std::uint16_t> channel_ids;
  std::vector<std::uint32_t> sequences;
  std::uint64_t file_first_ns = 0;
  bool file_has_messages = false;
  std::chrono::steady_clock::time_point chunk_opened;
  int part = 0;
  std::string stem;  // path without ".mcap"
  mutable std::mutex files_m;
  std::vector<std::string> files;
  std::string error;

  bool splitting() const { return options.split_size_bytes > 0 || options.split_duration_s > 0; }

  void open_file() {
    std::string path = splitting() ? fmt::format("{}_{:03}.mcap", stem, part++) : stem + ".mcap";
    writer = std::make_unique<Writer>(path, options.writer);
    std::map<std::string_view, std::uint16_t> schema_ids;
    channel_ids.clear();
    for (const auto& d : defs) {
      const auto& type = *d.topic->type;
      auto s = schema_ids.find(type.name);
      if (s == schema_ids.end()) {
        std::string idl = type.idl();
        auto id = writer->add_schema(type.name, "omgidl",
                                     {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
        s = schema_ids.emplace(type.name, id).first;
      }
      channel_ids.push_back(writer->add_channel(s->second, d.topic->name, "cdr",
                                                {{"qos", dds::describe(d.topic->qos)}, {"partition", d.partition}}));
    }
    file_has_messages = false;
    std::lock_guard lock(files_m);
    files.push_back(path);
  }

  void close_file() {
    if (!writer) return;
    writer->close();
    spdlog::info("record: closed {} ({} messages)", writer->path(), writer->message_count());
    writer.reset();
  }

  void write(const Sample& s) {
    if (options.split_duration_s > 0 && file_has_messages &&
        static_cast<double>(s.log_time_ns - std::min(s.log_time_ns, file_first_ns)) * 1e-9 >=
            options.split_duration_s) {
      close_file();
      open_file();
    }
    if (!file_has_messages) {
      file_first_ns = s.log_time_ns;
      file_has_messages = true;
    }
    if (writer->pending_bytes() == 0) chunk_opened = std::chrono::steady_clock::now();
    Message m;
    m.channel_id = channel_ids[s.channel];
    m.sequence = ++sequences[s.channel];
    m.log_time_ns = s.log_time_ns;
    m.publish_time_ns = s.publish_time_ns;
    m.data = s.data;
    writer->write(m);
    ++shared->written[s.channel];
    if (options.split_size_bytes > 0 && writer->size_bytes() >= options.split_size_bytes) {
      close_file();
      open_file();
    }
  }

  void run() {
    std::deque<Sample> batch;
    const auto max_age = std::chrono::duration<double>(options.max_chunk_age_s);
    while (true) {
      bool closing;
      {
        std::unique_lock lock(shared->m);
        shared->cv.wait_for(lock, std::chrono::milliseconds(100),
                            [&] { return shared->closing || !shared->queue.empty(); });
        batch.swap(shared->queue);
        shared->queued_bytes = 0;
        closing = shared->closing;
      }
      try {
        for (const auto& s : batch)
          if (writer) write(s);
        if (writer && writer->pending_bytes() > 0 && options.max_chunk_age_s > 0 &&
            std::chrono::steady_clock::now() - chunk_opened >= max_age)
          writer->flush();
      } catch (const Error& e) {
        spdlog::error("record: {}; recording stopped", e.what());
        std::lock_guard lock(files_m);
        error = e.what();
        writer.reset();
      }
      batch.clear();
      if (closing) {
        std::lock_guard lock(shared->m);
        if (shared->queue.empty()) break;
      }
    }
    try {
      close_file();
    } catch (const Error& e) {
      spdlog::error("record: {}", e.what());
      std::lock_guard lock(files_m);
      if (error.empty()) error = e.what();
    }
  }
};

Recorder::Recorder(dds::Participant participant, RecorderOptions options) : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.participant = std::move(participant);
  d.options = std::move(options);
  d.defs = dds::topic_channels(d.options.topics, d.options.partitions);
  if (d.defs.empty()) throw Error("record: nothing to record (no topics, or per-team topics with no partition)");
  if (d.defs.size() > 0xFFFF) throw Error("record: too many channels");
  // Output naming.
  std::filesystem::path out(d.options.output);
  if (out.extension() == ".mcap") {
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    d.stem = (out.parent_path() / out.stem()).string();
  } else {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (!std::filesystem::is_directory(out))
      throw Error(fmt::format("record: -o {}: not a folder and not a .mcap file name", d.options.output));
    std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    d.stem = (out / fmt::format("swarm_{:04}{:02}{:02}_{:02}{:02}{:02}", tm.tm_year + 1900, tm.tm_mon + 1,
                                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec))
                 .string();
  }
  d.sequences.assign(d.defs.size(), 0);
  d.shared = std::make_shared<Shared>(d.defs.size());
  d.shared->max_queue_bytes = d.options.max_queue_bytes;
  d.open_file();  // throws on a bad path, before any reader exists
  d.participant.on_event([shared = d.shared](const dds::Event& e) {
    if (e.kind != dds::EventKind::sample_lost) return;
    std::lock_guard lock(shared->m);
    shared->lost[e.topic] += static_cast<std::uint64_t>(std::max(e.change, 0));
  });
  d.thread = std::thread([&d] { d.run(); });
  try {
    for (std::size_t i = 0; i < d.defs.size(); ++i) {
      dds::EndpointOptions eo;
      eo.partition = d.defs[i].partition;
      d.readers.push_back(d.participant.raw_reader(
          d.defs[i].topic->name, *d.defs[i].topic->type, eo,
          [shared = d.shared, i](std::span<const std::uint8_t> cdr, const dds::SampleInfo& info) -> std::string {
            const auto log_ns = system_now_ns();
            ++shared->received[i];
            std::lock_guard lock(shared->m);
            if (shared->closing) return "";
            if (shared->queued_bytes + cdr.size() > shared->max_queue_bytes) {
              ++shared->dropped[i];
              return "";
            }
            shared->queued_bytes += cdr.size();
            auto pub = info.source_timestamp_ns > 0 ? static_cast<std::uint64_t>(info.source_timestamp_ns) : log_ns;
            shared->queue.push_back({i, log_ns, pub, {cdr.begin(), cdr.end()}});
            shared->cv.notify_one();
            return "";
          }));
    }
  } catch (...) {
    stop();
    throw;
  }
}

Recorder::~Recorder() { stop(); }

void Recorder::stop() {
  auto& d = *impl_;
  if (d.stopped) return;
  d.stopped = true;
  d.readers.clear();  // no new samples; what is queued is still written
  d.participant.on_event({});
  {
    std::lock_guard lock(d.shared->m);
    d.shared->closing = true;
  }
  d.shared->cv.notify_all();
  if (d.thread.joinable()) d.thread.join();
}

RecorderCounts Recorder::counts() const {
  const auto& d = *impl_;
  RecorderCounts c;
  for (std::size_t i = 0; i < d.defs.size(); ++i)
    c.channels.push_back({std::string(d.defs[i].topic->name), d.defs[i].partition, d.shared->received[i].load(),
                          d.shared->written[i].load(), d.shared->dropped[i].load()});
  std::lock_guard lock(d.shared->m);
  c.lost_by_topic = d.shared->lost;
  return c;
}

std::vector<std::string> Recorder::files() const {
  std::lock_guard lock(impl_->files_m);
  return impl_->files;
}

std::string Recorder::error() const {
  std::lock_guard lock(impl_->files_m);
  return impl_->error;
}

}  // namespace swarm::mcap
