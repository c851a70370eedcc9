// Records DDS topics into MCAP files. One raw reader per (topic, partition); its callback,
// on the vendor's receive thread, only stamps the sample and queues it (never waits on the
// disk); one writer thread drains the queue into the file, closing chunks when full or
// `max_chunk_age_s` old, and starting a new file at the split size or duration.
//
// log_time = receive time (system clock, ns); publish_time = the sample's source timestamp
// (the receive time when the vendor gives none). Thread-safe: stop() and counts() may be
// called from any thread.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "swarm/dds/participant.hpp"
#include "swarm/mcap/writer.hpp"

namespace swarm::mcap {

struct RecorderOptions {
  std::vector<const dds::TopicInfo*> topics;
  // Per-team topics are recorded in each of these partitions; per-instance topics (one
  // partition per vehicle) with one reader of every instance (partition ""); the others in
  // the default partition.
  std::vector<std::string> partitions = {"red", "blue"};
  // A file name ending in ".mcap", or a folder (created) that gets swarm_<UTC time>.mcap.
  // With splitting, parts are <stem>_000.mcap, <stem>_001.mcap, ...
  std::string output = ".";
  std::uint64_t split_size_bytes = 0;  // 0: no size split
  double split_duration_s = 0;         // 0: no time split (log time since the file's first message)
  double max_chunk_age_s = 1.0;        // close a chunk this long after its first message (0: only when full)
  WriterOptions writer;
  std::uint64_t max_queue_bytes = 256ull << 20;  // beyond this, samples are dropped and counted
};

struct ChannelCounts {
  std::string topic;
  std::string partition;
  std::uint64_t received = 0;  // delivered by DDS to the recorder
  std::uint64_t written = 0;   // into a file
  std::uint64_t dropped = 0;   // the queue was full (the disk did not keep up)
};

struct RecorderCounts {
  std::vector<ChannelCounts> channels;
  std::map<std::string, std::uint64_t> lost_by_topic;  // the DDS layer's sample_lost events
};

class Recorder {
 public:
  // Opens the first file and creates the readers; throws swarm::Error (bad output path,
  // nothing to record).
  Recorder(dds::Participant participant, RecorderOptions options);
  ~Recorder();  // stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Deletes the readers, writes what is queued and closes the file. Idempotent.
  void stop();
  RecorderCounts counts() const;
  // The files written so far (the last one is open until stop()).
  std::vector<std::string> files() const;
  // "" or why the writer thread stopped writing (e.g. a full disk).
  std::string error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::mcap
