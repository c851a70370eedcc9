#include "replay_compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "swarm/mcap/reader.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::bench {

namespace {

struct Sample {
  std::int64_t log_ns;
  std::vector<std::uint8_t> data;
};
using ChannelKey = std::pair<std::string, std::string>;  // topic, partition
// A stream: one instance (key hash) of one channel. Samples of different instances (the
// poses of a tick, one writer each) may reach a recorder in any order; one instance's
// stream may not change.
using StreamKey = std::pair<ChannelKey, msg::KeyHash>;

struct Recording {
  std::map<ChannelKey, std::uint64_t> channels;  // messages per channel
  std::map<StreamKey, std::vector<Sample>> streams;
  std::vector<ChannelKey> order;  // every message's channel, in log-time order
  std::uint64_t messages = 0;
  std::int64_t first_ns = 0;
};

Recording load(const std::string& path) {
  Recording r;
  mcap::Reader reader(path);
  auto status = reader.read_messages(mcap::ReadOrder::log_time, [&](const mcap::MessageView& v) {
    auto p = v.channel.metadata.find("partition");
    ChannelKey key{v.channel.topic, p == v.channel.metadata.end() ? "" : p->second};
    msg::KeyHash k{};
    const auto* type = v.schema ? msg::find_type(v.schema->name) : nullptr;
    if (type && type->keyed) type->key_hash(v.message.data, k);
    if (r.messages == 0) r.first_ns = static_cast<std::int64_t>(v.message.log_time_ns);
    ++r.channels[key];
    r.streams[{key, k}].push_back({static_cast<std::int64_t>(v.message.log_time_ns), {v.message.data.begin(), v.message.data.end()}});
    r.order.push_back(key);
    ++r.messages;
    return true;
  });
  if (!status.ok) std::printf("%s: %s\n", path.c_str(), status.message.c_str());
  return r;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size() - 1)))];
}

}  // namespace

int run_replay_compare(const std::string& recorded, const std::string& replayed) {
  auto a = load(recorded), b = load(replayed);
  std::printf("recorded: %s (%llu messages)\nreplayed: %s (%llu messages)\n\n", recorded.c_str(),
              static_cast<unsigned long long>(a.messages), replayed.c_str(), static_cast<unsigned long long>(b.messages));
  std::printf("%-30s %-10s %9s %9s %9s %9s\n", "topic", "partition", "recorded", "replayed", "instances", "differ");
  bool same = true;
  // Matched pairs (message i of an instance's stream in both files, same bytes): log times.
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  std::map<std::int64_t, std::string> topic_at;  // recorded log time -> topic (for the worst errors)
  std::map<ChannelKey, std::pair<std::size_t, std::size_t>> differ;  // (instances, messages that differ or miss)
  // Within a stream, samples are matched by content (every sample of an instance differs:
  // its stamp or tick), so that one missing sample does not shift the rest.
  std::vector<std::string> missing_notes;
  const std::int64_t a_first = a.first_ns;
  for (const auto& [key, list] : a.streams) {
    auto it = b.streams.find(key);
    const std::vector<Sample> none;
    const auto& other = it == b.streams.end() ? none : it->second;
    std::map<std::vector<std::uint8_t>, std::vector<std::size_t>> where;  // bytes -> indexes in `other`, reversed
    for (std::size_t j = other.size(); j-- > 0;) where[other[j].data].push_back(j);
    auto& d = differ[key.first];
    ++d.first;
    std::size_t matched = 0, last = 0;
    bool any = false;
    for (const auto& x : list) {
      auto w = where.find(x.data);
      if (w == where.end() || w->second.empty()) {
        ++d.second;  // missing from the replay
        if (missing_notes.size() < 8)
          missing_notes.push_back(fmt::format("{} [{}]: a sample recorded at +{:.3f} s is not in the replay", key.first.first,
                                              key.first.second, static_cast<double>(x.log_ns - a_first) * 1e-9));
        continue;
      }
      std::size_t j = w->second.back();
      w->second.pop_back();
      if (any && j < last) ++d.second;  // out of order
      last = j;
      any = true;
      ++matched;
      pairs.emplace_back(x.log_ns, other[j].log_ns);
      topic_at[x.log_ns] = key.first.first;
    }
    d.second += other.size() - matched;  // in the replay only
  }
  for (const auto& [key, n] : a.channels) {
    auto m = b.channels.count(key) ? b.channels.at(key) : 0;
    const auto& d = differ[key];
    same = same && d.second == 0 && n == m;
    std::printf("%-30s %-10s %9llu %9llu %9zu %9zu\n", key.first.c_str(), key.second.empty() ? "-" : key.second.c_str(),
                static_cast<unsigned long long>(n), static_cast<unsigned long long>(m), d.first, d.second);
  }
  for (const auto& [key, n] : b.channels)
    if (!a.channels.count(key)) {
      same = false;
      std::printf("%-30s %-10s %9d %9llu (only in the replay)\n", key.first.c_str(), key.second.c_str(), 0,
                  static_cast<unsigned long long>(n));
    }
  for (const auto& n : missing_notes) std::printf("  %s\n", n.c_str());
  std::size_t in_place = 0;
  for (std::size_t i = 0; i < std::min(a.order.size(), b.order.size()); ++i) in_place += a.order[i] == b.order[i];
  std::printf("\nsample stream: %s; global order: %zu of %zu messages at the same place (messages of one\n"
              "tick from different writers may swap)\n",
              same ? "the same (every instance of every channel: same messages, same contents, same order)"
                   : "DIFFERENT (see the differ column: missing or changed messages)",
              in_place,
              a.order.size());
  if (pairs.empty()) return same ? 0 : 1;
  // Timing: each message's offset from the file's first message, replay minus recording.
  // The replay is anchored on its first message; the DDS latency of the replay (to the
  // second recorder) is in every figure. Also shown with the median offset taken out (a
  // constant shift: e.g. the first message's own latency).
  std::sort(pairs.begin(), pairs.end());
  const auto a0 = pairs.front().first, b0 = pairs.front().second;
  std::vector<double> err_ms;
  for (const auto& [ta, tb] : pairs) err_ms.push_back(static_cast<double>((tb - b0) - (ta - a0)) * 1e-6);
  const double shift = quantile(err_ms, 0.5);
  auto report = [&](const char* what, double offset) {
    std::vector<double> abs_ms;
    for (double e : err_ms) abs_ms.push_back(std::fabs(e - offset));
    const auto within = std::count_if(abs_ms.begin(), abs_ms.end(), [](double e) { return e <= 2.0; });
    std::printf("  %s: |error| median %.3f  p90 %.3f  p99 %.3f  p99.9 %.3f  max %.3f ms; within 2 ms: %.2f%% (%lld of %zu)\n",
                what, quantile(abs_ms, 0.5), quantile(abs_ms, 0.9), quantile(abs_ms, 0.99), quantile(abs_ms, 0.999),
                quantile(abs_ms, 1.0), 100.0 * static_cast<double>(within) / static_cast<double>(abs_ms.size()),
                static_cast<long long>(within), abs_ms.size());
  };
  std::printf("timing error over %zu messages (replay minus recording; signed: min %.3f, median %.3f, max %.3f ms):\n",
              pairs.size(), *std::min_element(err_ms.begin(), err_ms.end()), shift,
              *std::max_element(err_ms.begin(), err_ms.end()));
  report("from the first message", 0.0);
  report(fmt::format("median shift ({:+.3f} ms) out", shift).c_str(), shift);
  // Where the worst ones are: recorded time and topic.
  std::vector<std::size_t> idx(pairs.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](auto x, auto y) { return std::fabs(err_ms[x] - shift) > std::fabs(err_ms[y] - shift); });
  std::printf("  worst:");
  for (std::size_t k = 0; k < std::min<std::size_t>(5, idx.size()); ++k)
    std::printf(" %+.2f ms at +%.3f s (%s);", err_ms[idx[k]] - shift,
                static_cast<double>(pairs[idx[k]].first - a0) * 1e-9, topic_at[pairs[idx[k]].first].c_str());
  std::printf("\n");
  return same ? 0 : 1;
}

}  // namespace swarm::bench
