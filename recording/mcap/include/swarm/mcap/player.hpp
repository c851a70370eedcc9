// Replays an MCAP file onto DDS with its recorded timing: one raw writer per channel, with
// the topic table's QoS (or, for a topic this build does not know, the channel's "qos"
// metadata) in the channel's "partition". Messages go out in log-time order; message i is
// written (log_time_i - log_time_first) / rate after the first. Per-instance topics (one
// partition per vehicle) get a writer per instance found in the file, made before playing.
// Not thread-safe; `stop` may be set from any thread (e.g. a signal handler).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "swarm/dds/participant.hpp"
#include "swarm/mcap/reader.hpp"

namespace swarm::mcap {

struct PlayerOptions {
  double rate = 1.0;            // 2: twice as fast
  bool loop = false;            // start again at the end, until stopped
  double start_offset_s = 0;    // skip the first seconds of the file
  std::vector<std::string> topics;  // only these (empty: all)
  double wait_match_s = 5;      // how long wait_for_subscribers() waits
  // After the matches, wait this long before the first message: DDS matching is one-sided,
  // and a volatile reader drops what a writer sends before the reader has matched it too.
  double settle_s = 0.25;
  // Each message's wait ends with a spin (yield) this long instead of a sleep: sleeps wake
  // late. 0: sleep only.
  double spin_s = 0.0015;
};

struct PlayerChannel {
  std::uint16_t id = 0;
  std::string topic;
  std::string partition;
  std::string type;
  std::string skipped;          // "" or why this channel is not replayed
  std::uint64_t published = 0;
  std::uint64_t failed = 0;     // write_cdr() refused
};

// How late the player wrote each message against its schedule (the last play() pass): its
// own timing, before DDS latency.
struct PlayerTiming {
  std::uint64_t messages = 0;
  double median_late_ms = 0, p99_late_ms = 0, max_late_ms = 0;
  std::uint64_t over_2ms = 0;
};

class Player {
 public:
  // Opens the file and creates the writers; throws swarm::Error when the file cannot be
  // read or none of its channels can be replayed.
  Player(dds::Participant participant, std::string path, PlayerOptions options);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  // Waits up to wait_match_s for a subscriber on every replayed channel; returns the
  // "topic [partition]" of those still without one.
  std::vector<std::string> wait_for_subscribers();
  // Publishes the file (again and again with `loop`) until the end or `stop`. Returns how
  // the (last) read of the file ended: a truncated file replays up to its last complete chunk.
  ReadStatus play(const std::atomic<bool>& stop);
  const std::vector<PlayerChannel>& channels() const;
  PlayerTiming timing() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::mcap
