#include "swarm/mcap/player.hpp"

#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <thread>

#include "swarm/core/error.hpp"
#include "swarm/mcap/qos_text.hpp"

namespace swarm::mcap {

struct Player::Impl {
  dds::Participant participant;
  std::string path;
  PlayerOptions options;
  std::unique_ptr<Reader> reader;
  std::vector<PlayerChannel> channels;
  std::map<std::uint16_t, std::pair<dds::RawWriter, std::size_t>> writers;  // channel id -> writer, index
  std::vector<float> late_ms;  // per message of the last pass: write time minus its scheduled time
};

namespace {

std::string label(const PlayerChannel& c) {
  return c.partition.empty() ? c.topic : fmt::format("{} [{}]", c.topic, c.partition);
}

// Sleeps until `target` in steps of at most 100 ms (a stop request is seen quickly), waking
// `spin` early, then yields until the time: a sleep alone wakes late by the timer slack and
// the scheduler's delay (up to milliseconds on loaded cores); the short spin takes that out.
void wait_until(std::chrono::steady_clock::time_point target, std::chrono::steady_clock::duration spin,
                const std::atomic<bool>& stop) {
  while (!stop) {
    auto now = std::chrono::steady_clock::now();
    if (now >= target) return;
    if (target - now > spin) {
      std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(target - now - spin,
                                                                                std::chrono::milliseconds(100)));
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace

Player::Player(dds::Participant participant, std::string path, PlayerOptions options)
    : impl_(std::make_unique<Impl>()) {
  auto& d = *impl_;
  d.participant = std::move(participant);
  d.path = std::move(path);
  d.options = std::move(options);
  if (!(d.options.rate > 0)) throw Error(fmt::format("--rate {}: must be above 0", d.options.rate));
  d.reader = std::make_unique<Reader>(d.path);
  if (!d.reader->index_status().ok) spdlog::warn("replay: {}", d.reader->index_status().message);
  for (const auto& t : d.options.topics) {
    bool found = std::any_of(d.reader->channels().begin(), d.reader->channels().end(),
                             [&](const auto& c) { return c.second.topic == t; });
    if (!found) throw Error(fmt::format("--topics: {} has no channel '{}' (swarm info lists them)", d.path, t));
  }
  for (const auto& [id, ch] : d.reader->channels()) {
    PlayerChannel pc;
    pc.id = id;
    pc.topic = ch.topic;
    if (auto p = ch.metadata.find("partition"); p != ch.metadata.end()) pc.partition = p->second;
    auto s = d.reader->schemas().find(ch.schema_id);
    if (s != d.reader->schemas().end()) pc.type = s->second.name;
    const msg::TypeSupport* type = msg::find_type(pc.type);
    // A channel the summary says is empty needs no writer (and waits for no subscriber):
    // the recorder opens some topics in several partitions that not all were used.
    const auto& stats = d.reader->statistics();
    bool empty = stats && (!stats->channel_message_counts.count(id) || stats->channel_message_counts.at(id) == 0);
    if (empty) {
      pc.skipped = "no messages";
    } else if (!d.options.topics.empty() &&
        std::find(d.options.topics.begin(), d.options.topics.end(), ch.topic) == d.options.topics.end()) {
      pc.skipped = "not in --topics";
    } else if (ch.message_encoding != "cdr") {
      pc.skipped = fmt::format("message encoding '{}' is not cdr", ch.message_encoding);
    } else if (!type) {
      pc.skipped = fmt::format("type '{}' is not known to this build", pc.type);
    } else {
      dds::EndpointOptions eo;
      eo.partition = pc.partition;
      if (!dds::find_topic(ch.topic)) {
        std::string why;
        auto q = ch.metadata.count("qos") ? parse_qos(ch.metadata.at("qos"), &why) : std::nullopt;
        if (!q) {
          pc.skipped = fmt::format("topic not in the topic table and no readable qos metadata ({})",
                                   why.empty() ? "none" : why);
        } else {
          eo.qos = q;
        }
      }
      if (pc.skipped.empty()) {
        try {
          d.writers.emplace(id, std::make_pair(d.participant.raw_writer(ch.topic, *type, eo), d.channels.size()));
        } catch (const Error& e) {
          pc.skipped = e.what();
        }
      }
    }
    if (empty) {
      spdlog::debug("replay: skipping channel {} ({}): no messages", id, label(pc));
    } else if (!pc.skipped.empty()) {
      spdlog::warn("replay: skipping channel {} ({}): {}", id, label(pc), pc.skipped);
    }
    d.channels.push_back(std::move(pc));
  }
  if (d.writers.empty()) throw Error(fmt::format("{}: no channel can be replayed", d.path));
  // Per-instance topics (each vehicle's pose in its own partition): one pass over the file
  // registers every instance, so that each instance's writer exists, and its readers can
  // match it, before the first message (wait_for_subscribers() waits for them all).
  std::map<std::uint16_t, dds::RawWriter*> per_instance;
  for (auto& [id, w] : d.writers)
    if (const auto* t = dds::find_topic(w.first.topic()); t && !t->instance_partition.empty() &&
                                                         d.channels[w.second].partition.empty())
      per_instance[id] = &w.first;
  if (!per_instance.empty())
    d.reader->read_messages(ReadOrder::file, [&](const MessageView& v) {
      if (auto w = per_instance.find(v.channel.id); w != per_instance.end()) w->second->register_instance_cdr(v.message.data);
      return true;
    });
}

Player::~Player() = default;

std::vector<std::string> Player::wait_for_subscribers() {
  auto& d = *impl_;
  auto deadline = std::chrono::steady_clock::now() +
                  std::chrono::milliseconds(static_cast<long>(std::max(0.0, d.options.wait_match_s) * 1000));
  std::vector<std::string> missing;
  for (auto& [id, w] : d.writers) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (!w.first.wait_matched(1, std::max(left, std::chrono::milliseconds(0))))
      missing.push_back(label(d.channels[w.second]));
  }
  if (missing.size() < d.writers.size() && d.options.settle_s > 0)
    std::this_thread::sleep_for(std::chrono::duration<double>(d.options.settle_s));
  return missing;
}

ReadStatus Player::play(const std::atomic<bool>& stop) {
  auto& d = *impl_;
  ReadStatus status;
  bool published = false;  // in this pass: a loop over a file with nothing to send must end
  do {
    published = false;
    d.late_ms.clear();
    bool started = false, timed = false;
    std::uint64_t first_ns = 0, base_ns = 0;
    std::chrono::steady_clock::time_point t0;
    const auto spin = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(std::max(0.0, d.options.spin_s)));
    status = d.reader->read_messages(ReadOrder::log_time, [&](const MessageView& v) {
      if (stop) return false;
      const auto log_ns = v.message.log_time_ns;
      if (!started) {
        started = true;
        first_ns = log_ns;
      }
      if (static_cast<double>(log_ns - first_ns) * 1e-9 < d.options.start_offset_s) return true;
      auto w = d.writers.find(v.channel.id);
      if (w == d.writers.end()) return true;
      if (!timed) {
        timed = true;
        base_ns = log_ns;
        t0 = std::chrono::steady_clock::now();
      }
      auto target = t0 + std::chrono::nanoseconds(
                             static_cast<std::int64_t>(static_cast<double>(log_ns - base_ns) / d.options.rate));
      wait_until(target, spin, stop);
      if (stop) return false;
      d.late_ms.push_back(std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - target).count());
      auto& pc = d.channels[w->second.second];
      if (w->second.first.write_cdr(v.message.data)) ++pc.published;
      else ++pc.failed;
      published = true;
      return true;
    });
    if (!status.ok) spdlog::warn("replay: {}", status.message);
  } while (d.options.loop && !stop && published);
  // Reliable samples still in flight must reach their readers before the writers go.
  for (auto& [id, w] : d.writers)
    if (!w.first.wait_acknowledged(std::chrono::seconds(2)))
      spdlog::warn("replay: {}: not every sample was acknowledged within 2 s", w.first.topic());
  return status;
}

const std::vector<PlayerChannel>& Player::channels() const { return impl_->channels; }

PlayerTiming Player::timing() const {
  auto v = impl_->late_ms;
  PlayerTiming t;
  if (v.empty()) return t;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]); };
  t.messages = v.size();
  t.median_late_ms = at(0.5);
  t.p99_late_ms = at(0.99);
  t.max_late_ms = v.back();
  t.over_2ms = static_cast<std::uint64_t>(std::count_if(v.begin(), v.end(), [](float x) { return x > 2.0f; }));
  return t;
}

}  // namespace swarm::mcap
