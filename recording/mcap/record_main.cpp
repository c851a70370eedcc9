// `swarm record`: record DDS topics into MCAP files (like `ros2 bag record`).
#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"
#include "swarm/mcap/recorder.hpp"
#include "swarm/mcap/recover.hpp"
#include "swarm/mcap/topic_selection.hpp"

using namespace std::chrono_literals;

namespace {

struct Options {
  swarm::cli::DdsFlags dds;
  std::string log_level = "info", compression = "zstd", recover_file;
  swarm::mcap::TopicSelection sel;
  swarm::mcap::RecorderOptions ro;
  std::vector<std::string> partitions;
  double duration_s = 0;
  std::uint64_t chunk_size = ro.writer.chunk_size_bytes;
  bool output_given = false, compression_given = false;  // -o, --compression

  void add(CLI::App& app) {
    app.add_option("topics", sel.names, "topics to record (swarm topics lists them)");
    app.add_flag("-a,--all", sel.all, "record every topic of the topic table");
    app.add_option("--regex", sel.regex, "record the topics whose whole name matches this regular expression");
    app.add_option("-o,--output", ro.output,
                   "a file name ending in .mcap, or a folder that gets swarm_<UTC time>.mcap; with splitting, "
                   "parts are <stem>_000.mcap, <stem>_001.mcap, ...")
        ->capture_default_str();
    app.add_option("--split-size", ro.split_size_bytes, "start a new file after this many bytes (0: never)");
    app.add_option("--split-duration", ro.split_duration_s, "start a new file after this many seconds (0: never)");
    app.add_option("--compression", compression, "chunk compression: zstd, lz4 or none")->capture_default_str();
    app.add_option("--chunk-size", chunk_size, "close a chunk once it holds this many bytes")->capture_default_str();
    app.add_option("--chunk-age", ro.max_chunk_age_s,
                   "close a chunk this many seconds after its first message, so a crash loses at most that "
                   "(0: only when full)")
        ->capture_default_str();
    app.add_flag("--fsync", ro.writer.fsync_chunks, "fsync the file after every chunk");
    app.add_option("--partition", partitions,
                   "partitions to record per-team topics in (default: red blue); other topics use the default partition");
    app.add_option("--duration", duration_s, "stop after this many seconds (0: until Ctrl-C)");
    app.add_option("--recover", recover_file,
                   "do not record: rewrite this cut-off file into a valid one (-o names it; default "
                   "FILE.recovered.mcap)");
    swarm::cli::add_dds_flags(app, dds);
    swarm::cli::add_log_flag(app, log_level);
  }
};

int recover(const Options& o) {
  std::string out = o.output_given ? o.ro.output : o.recover_file + ".recovered.mcap";
  auto r = swarm::mcap::recover(o.recover_file, out,
                                o.compression_given ? std::optional(swarm::mcap::parse_compression(o.compression))
                                                    : std::nullopt);
  std::printf("recovered %llu messages on %llu channels into %s\n", static_cast<unsigned long long>(r.messages),
              static_cast<unsigned long long>(r.channels), out.c_str());
  if (!r.source.message.empty()) std::printf("source: %s\n", r.source.message.c_str());
  for (const auto& b : r.source.skipped)
    std::printf("dropped the corrupt %s\n", swarm::mcap::describe(b).c_str());
  return swarm::cli::kExitOk;
}

// The recorder's options with the flags applied; throws swarm::Error on bad values.
swarm::mcap::RecorderOptions recorder_options(const Options& o) {
  auto ro = o.ro;
  ro.topics = swarm::mcap::select_topics(o.sel);
  if (!o.partitions.empty()) ro.partitions = o.partitions;
  ro.writer.compression = swarm::mcap::parse_compression(o.compression);
  if (o.chunk_size == 0) throw swarm::Error("--chunk-size must be above 0");
  ro.writer.chunk_size_bytes = o.chunk_size;
  if (ro.split_duration_s < 0 || o.duration_s < 0) throw swarm::Error("durations must not be negative");
  return ro;
}

// The per-topic table, the files and the total.
void print_counts(const swarm::mcap::Recorder& recorder) {
  auto counts = recorder.counts();
  std::printf("%-36s %-9s %10s %10s %8s %8s\n", "topic", "partition", "received", "written", "dropped", "lost");
  std::uint64_t total = 0;
  for (const auto& c : counts.channels) {
    auto lost = counts.lost_by_topic.count(c.topic) ? counts.lost_by_topic.at(c.topic) : 0;
    std::printf("%-36s %-9s %10llu %10llu %8llu %8llu\n", c.topic.c_str(), c.partition.empty() ? "-" : c.partition.c_str(),
                static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.written),
                static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(lost));
    total += c.written;
  }
  std::printf("(lost: samples the DDS layer reported as never delivered, per topic over all partitions)\n");
  for (const auto& f : recorder.files()) std::printf("file: %s\n", f.c_str());
  std::printf("%llu messages written\n", static_cast<unsigned long long>(total));
}

int record(const Options& o) {
  const auto ro = recorder_options(o);
  auto participant = swarm::dds::Participant::create(o.dds.options("swarm-record"));
  swarm::mcap::Recorder recorder(participant, ro);
  spdlog::info("record: {} topics into {} on {}", ro.topics.size(), recorder.files().front(), participant.describe());
  auto start = std::chrono::steady_clock::now();
  while (!swarm::cli::g_stop && recorder.error().empty()) {
    if (o.duration_s > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(o.duration_s))
      break;
    std::this_thread::sleep_for(50ms);
  }
  recorder.stop();
  print_counts(recorder);
  if (!recorder.error().empty()) {
    std::fprintf(stderr, "swarm record: %s\n", recorder.error().c_str());
    return swarm::cli::kExitFailed;
  }
  return swarm::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Record topics into MCAP files (CDR samples, omgidl schemas, chunked and indexed). "
               "Ctrl-C closes the file cleanly; a file cut off by a crash keeps every complete chunk "
               "(see --recover).",
               "swarm record"};
  Options o;
  o.add(app);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(o.log_level);
    o.output_given = app.count("--output") > 0;
    o.compression_given = app.count("--compression") > 0;
    return o.recover_file.empty() ? record(o) : recover(o);
  });
}
