#include "replay_compare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "swarm/mcap/reader.hpp"

namespace swarm::bench {

namespace {

struct Sample {
  std::int64_t log_ns;
  std::vector<std::uint8_t> data;
};
using ChannelKey = std::pair<std::string, std::string>;  // topic, partition

struct Recording {
  std::map<ChannelKey, std::vector<Sample>> channels;
  std::vector<ChannelKey> order;  // every message's channel, in log-time order
  std::uint64_t messages = 0;
};

Recording load(const std::string& path) {
  Recording r;
  mcap::Reader reader(path);
  auto status = reader.read_messages(mcap::ReadOrder::log_time, [&](const mcap::MessageView& v) {
    auto p = v.channel.metadata.find("partition");
    ChannelKey key{v.channel.topic, p == v.channel.metadata.end() ? "" : p->second};
    r.channels[key].push_back({static_cast<std::int64_t>(v.message.log_time_ns), {v.message.data.begin(), v.message.data.end()}});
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
  std::printf("%-30s %-10s %9s %9s %9s\n", "topic", "partition", "recorded", "replayed", "differ");
  bool same = true;
  // Matched pairs (message i of a channel in both files, same bytes): their log times.
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs;
  for (const auto& [key, list] : a.channels) {
    auto it = b.channels.find(key);
    const std::vector<Sample> none;
    const auto& other = it == b.channels.end() ? none : it->second;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < std::min(list.size(), other.size()); ++i) {
      if (list[i].data != other[i].data) {
        ++differ;
        continue;
      }
      pairs.emplace_back(list[i].log_ns, other[i].log_ns);
    }
    same = same && differ == 0 && list.size() == other.size();
    std::printf("%-30s %-10s %9zu %9zu %9zu\n", key.first.c_str(), key.second.empty() ? "-" : key.second.c_str(),
                list.size(), other.size(), differ);
  }
  for (const auto& [key, list] : b.channels)
    if (!a.channels.count(key)) {
      same = false;
      std::printf("%-30s %-10s %9d %9zu %9s (only in the replay)\n", key.first.c_str(), key.second.c_str(), 0, list.size(), "-");
    }
  std::size_t in_place = 0;
  for (std::size_t i = 0; i < std::min(a.order.size(), b.order.size()); ++i) in_place += a.order[i] == b.order[i];
  std::printf("\nsample stream: %s; global order: %zu of %zu messages at the same place (messages of one\n"
              "tick from different writers may swap)\n",
              same ? "the same (every channel: same messages, same contents, same order)" : "DIFFERENT", in_place,
              a.order.size());
  if (pairs.empty()) return same ? 0 : 1;
  // Timing: each message's offset from the file's first message, replay minus recording.
  // The replay is anchored on its first message; its DDS latency is in every figure.
  std::sort(pairs.begin(), pairs.end());
  const auto a0 = pairs.front().first, b0 = pairs.front().second;
  std::vector<double> err_ms, abs_ms;
  for (const auto& [ta, tb] : pairs) {
    double e = static_cast<double>((tb - b0) - (ta - a0)) * 1e-6;
    err_ms.push_back(e);
    abs_ms.push_back(std::fabs(e));
  }
  const auto within = std::count_if(abs_ms.begin(), abs_ms.end(), [](double e) { return e <= 2.0; });
  std::printf("timing error over %zu messages (ms, replay minus recording, from the first message):\n"
              "  signed: min %.3f  median %.3f  max %.3f\n"
              "  |error|: median %.3f  p90 %.3f  p99 %.3f  p99.9 %.3f  max %.3f\n"
              "  within 2 ms: %.2f%% (%lld of %zu)\n",
              pairs.size(), *std::min_element(err_ms.begin(), err_ms.end()), quantile(err_ms, 0.5),
              *std::max_element(err_ms.begin(), err_ms.end()), quantile(abs_ms, 0.5), quantile(abs_ms, 0.9),
              quantile(abs_ms, 0.99), quantile(abs_ms, 0.999), quantile(abs_ms, 1.0),
              100.0 * static_cast<double>(within) / static_cast<double>(pairs.size()), static_cast<long long>(within),
              pairs.size());
  return same ? 0 : 1;
}

}  // namespace swarm::bench
