// `swarm view`: watch the swarm live. A DDS participant that serves every topic of the topic
// table (each partition as the recorder reads it) over the Foxglove WebSocket protocol, with
// the same omgidl schemas and cdr encoding as our MCAP files, plus a scene of the arena
// (foxglove.SceneUpdate), match metrics and the server's own counters; the same port serves
// a page that draws the arena in any browser.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/cli/scenario_flags.hpp"
#include "swarm/core/clock.hpp"
#include "swarm/core/error.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/render/replay.hpp"
#include "swarm/view/page.hpp"
#include "swarm/view/scene.hpp"
#include "swarm/view/ws_server.hpp"

using namespace std::chrono_literals;
namespace dds = swarm::dds;
namespace msg = swarm::msg;
namespace view = swarm::view;

namespace {

struct Options {
  swarm::cli::DdsFlags dds;
  swarm::cli::ScenarioFlags scenario;
  std::string log_level = "info", address = "127.0.0.1";
  int port = 8765, queue = 32;
  std::vector<std::string> partitions = {"red", "blue"}, max_rates;
  double scene_rate_hz = 10, duration_s = 0;
};

// "--max-rate TOPIC=HZ" entries, checked: a topic of the table (or the view's own), a rate in range.
std::map<std::string, double> parse_max_rates(const std::vector<std::string>& entries) {
  std::map<std::string, double> out;
  for (const auto& e : entries) {
    const auto eq = e.rfind('=');
    if (eq == std::string::npos || eq == 0)
      throw swarm::Error(fmt::format("--max-rate {}: expected TOPIC=HZ (swarm topics lists the topics)", e));
    const std::string topic = e.substr(0, eq), rate = e.substr(eq + 1);
    if (!dds::find_topic(topic) && topic != view::kSceneTopic && topic != view::kMetricsTopic)
      throw swarm::Error(fmt::format("--max-rate {}: no topic {} (swarm topics lists them)", e, topic));
    double hz = 0;
    std::size_t used = 0;
    try {
      hz = std::stod(rate, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != rate.size())
      throw swarm::Error(fmt::format("--max-rate {}: {} is not a number of messages per second", e, rate));
    if (!swarm::limits::kRateHz.contains(hz))
      throw swarm::Error(fmt::format("--max-rate {}: {}", e, swarm::out_of_range(hz, swarm::limits::kRateHz)));
    out[topic] = hz;
  }
  return out;
}

// The channel name of a (topic, partition): the topic, under its partition's name when it has one.
std::string channel_topic(const dds::TopicChannel& c) {
  return c.partition.empty() ? std::string(c.topic->name) : c.partition + "/" + std::string(c.topic->name);
}

// The live arena for the scene: the decoded samples of the last few seconds, in the form
// `swarm render` draws a recording from (render::Replay), and the current match's counts.
class Arena {
 public:
  explicit Arena(swarm::sim::Scenario s) : scenario_(std::move(s)) {}

  // On a vendor thread: the bytes of a sample on a topic the scene uses.
  void add(std::string_view topic, std::span<const std::uint8_t> cdr) {
    const auto t = swarm::system_now_ns();
    std::lock_guard lock(m_);
    if (topic == dds::topic::kMocapPose) {
      msg::VehiclePose p;
      if (decode(cdr, p)) replay_.poses[p.vehicle_id].push_back({t, p});
    } else if (topic == dds::topic::kAgentState) {
      msg::AgentState a;
      if (!decode(cdr, a)) return;
      auto& last = last_state_[a.vehicle_id];
      if (last && *last != a.state) ++counts_.switches;
      last = a.state;
      replay_.states[a.vehicle_id].push_back({t, a});
    } else if (topic == dds::topic::kCombatEvent) {
      msg::CombatEvent e;
      if (!decode(cdr, e)) return;
      new_match(e.match_id);
      if (e.kind == msg::CombatEventKind::shot) ++counts_.shots;
      if (e.kind == msg::CombatEventKind::kill) ++counts_.kills;
      replay_.events.push_back({t, e});
    } else if (topic == dds::topic::kMatchStatus) {
      msg::MatchStatus s;
      if (!decode(cdr, s)) return;
      new_match(s.match_id);
      replay_.statuses.push_back({t, s});
    } else if (topic == dds::topic::kSimClock) {
      msg::SimClock c;
      if (!decode(cdr, c)) return;
      new_match(c.match_id);
      replay_.clocks.push_back({t, c});
    }
  }

  // The scene and metrics messages of now.
  std::pair<std::string, std::string> frame(std::uint64_t t) {
    std::lock_guard lock(m_);
    trim(t);
    auto snap = swarm::render::snapshot_at(replay_, t);
    if (snap.sim_time_s) {
      int alive = 0;
      for (const auto& v : snap.vehicles) alive += v.alive && v.state ? 1 : 0;
      if (last_sim_s_ && *snap.sim_time_s > *last_sim_s_)
        counts_.agent_minutes += alive * (*snap.sim_time_s - *last_sim_s_) / 60;
      last_sim_s_ = snap.sim_time_s;
    }
    return {view::scene_update_json(scenario_, snap, t), view::metrics_json(snap, counts_)};
  }
  std::uint64_t undecodable() const {
    std::lock_guard lock(m_);
    return undecodable_;
  }

 private:
  template <class T>
  bool decode(std::span<const std::uint8_t> cdr, T& out) {
    if (msg::type_support<T>().decode(cdr, &out).empty()) return true;
    ++undecodable_;
    return false;
  }
  void new_match(std::uint32_t id) {
    if (match_ && *match_ == id) return;
    match_ = id;
    counts_ = {};
    last_state_.clear();
    last_sim_s_.reset();
    replay_.events.clear();
  }
  // Keeps 5 s of poses, states, clocks and statuses (the newest of each always), and a
  // vehicle only while it has a pose that recent.
  void trim(std::uint64_t t) {
    const std::uint64_t keep = t > 5'000'000'000ull ? t - 5'000'000'000ull : 0;
    auto cut = [keep](auto& v) {
      std::size_t n = 0;
      while (n + 1 < v.size() && v[n].log_time_ns < keep) ++n;
      v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
    };
    for (auto it = replay_.poses.begin(); it != replay_.poses.end();) {
      if (it->second.empty() || it->second.back().log_time_ns < keep) {
        replay_.states.erase(it->first);
        it = replay_.poses.erase(it);
        continue;
      }
      cut(it->second);
      ++it;
    }
    for (auto& [id, s] : replay_.states) cut(s);
    cut(replay_.clocks);
    cut(replay_.statuses);
  }

  swarm::sim::Scenario scenario_;
  mutable std::mutex m_;
  swarm::render::Replay replay_;
  view::MatchCounts counts_;
  std::optional<std::uint32_t> match_;
  std::map<std::uint16_t, std::optional<msg::PfsmState>> last_state_;
  std::optional<double> last_sim_s_;
  std::uint64_t undecodable_ = 0;
};

bool scene_topic(std::string_view t) {
  return t == dds::topic::kMocapPose || t == dds::topic::kAgentState || t == dds::topic::kCombatEvent ||
         t == dds::topic::kMatchStatus || t == dds::topic::kSimClock;
}

std::string status_json(const view::ServerStats& s, std::uint64_t undecodable) {
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& c : s.channels)
    channels.push_back({{"topic", c.topic},
                        {"published", c.published},
                        {"throttled", c.throttled},
                        {"sent", c.sent},
                        {"dropped", c.dropped},
                        {"subscribers", c.subscribers}});
  return nlohmann::json{{"clients", s.clients},
                        {"connections", s.connections},
                        {"stalled", s.stalled},
                        {"latency_p50_ms", s.latency_p50_ms},
                        {"latency_p99_ms", s.latency_p99_ms},
                        {"undecodable", undecodable},
                        {"channels", channels}}
      .dump();
}

int run_view(const Options& o) {
  const auto rates = parse_max_rates(o.max_rates);
  if (o.partitions.empty()) throw swarm::Error("--partition: give at least one partition");
  auto scenario = o.scenario.load();
  view::ServerOptions so;
  so.address = view::bind_address(o.address);
  so.port = static_cast<std::uint16_t>(o.port);
  so.queue_messages = static_cast<std::size_t>(o.queue);
  so.page = std::string(view::kPage);
  view::WsServer server(so);

  std::vector<const dds::TopicInfo*> all;
  for (const auto& t : dds::topics()) all.push_back(&t);
  const auto defs = dds::topic_channels(all, o.partitions);
  auto rate_of = [&](std::string_view topic) {
    auto it = rates.find(std::string(topic));
    return it == rates.end() ? 0.0 : it->second;
  };
  std::vector<std::uint32_t> ids;
  for (const auto& d : defs)
    ids.push_back(server.add_channel({channel_topic(d), "cdr", std::string(d.topic->type->name), d.topic->type->idl(),
                                      "omgidl", rate_of(d.topic->name)}));
  const auto scene_id = server.add_channel({std::string(view::kSceneTopic), "json", "foxglove.SceneUpdate",
                                            view::scene_update_schema(), "jsonschema", rate_of(view::kSceneTopic)});
  const auto metrics_id = server.add_channel({std::string(view::kMetricsTopic), "json", "swarm.ViewMetrics",
                                              view::metrics_schema(), "jsonschema", rate_of(view::kMetricsTopic)});
  const auto status_id = server.add_channel(
      {std::string(view::kStatusTopic), "json", "swarm.ViewStatus", "{\"type\":\"object\"}", "jsonschema", 0});

  Arena arena(scenario);
  auto participant = dds::Participant::create(o.dds.options("swarm-view"));
  std::vector<dds::RawReader> readers;
  for (std::size_t i = 0; i < defs.size(); ++i) {
    dds::EndpointOptions eo;
    eo.partition = defs[i].partition;
    const bool for_scene = scene_topic(defs[i].topic->name);
    readers.push_back(participant.raw_reader(
        defs[i].topic->name, *defs[i].topic->type, eo,
        [&server, &arena, id = ids[i], name = defs[i].topic->name, for_scene](
            std::span<const std::uint8_t> cdr, const dds::SampleInfo& info) -> std::string {
          server.publish(id, swarm::system_now_ns(), cdr,
                         static_cast<std::uint64_t>(std::max<std::int64_t>(0, info.source_timestamp_ns)));
          if (for_scene) arena.add(name, cdr);
          return "";
        }));
  }
  spdlog::info(
      "view: {} channels on ws://{}:{}/ (open it in a browser, or in Foxglove as a Foxglove WebSocket "
      "connection); {} on {}",
      defs.size() + 3, so.address, server.port(), scenario.name, participant.describe());

  const auto period = std::chrono::duration<double>(1.0 / o.scene_rate_hz);
  const auto start = std::chrono::steady_clock::now();
  auto next_frame = start, next_status = start + 1s;
  std::uint64_t last_dropped = 0;
  std::string last_metrics;
  while (!swarm::cli::g_stop) {
    const auto now = std::chrono::steady_clock::now();
    if (o.duration_s > 0 && now - start >= std::chrono::duration<double>(o.duration_s)) break;
    if (now >= next_frame) {
      const auto t = swarm::system_now_ns();
      auto [scene, metrics] = arena.frame(t);
      server.publish(scene_id, t, scene);
      server.publish(metrics_id, t, metrics);
      last_metrics = metrics;
      server.broadcast_time(t);
      next_frame += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      if (next_frame < now) next_frame = now;
    }
    if (now >= next_status) {
      auto st = server.stats();
      server.publish(status_id, swarm::system_now_ns(), status_json(st, arena.undecodable()));
      std::uint64_t dropped = 0;
      for (const auto& c : st.channels) dropped += c.dropped;
      if (dropped != last_dropped) {
        for (const auto& c : st.channels)
          if (c.dropped > 0) spdlog::warn("view: {}: {} messages dropped for slow clients so far", c.topic, c.dropped);
        last_dropped = dropped;
      }
      next_status += 1s;
    }
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        10ms, std::max<std::chrono::steady_clock::duration>(0ms, next_frame - std::chrono::steady_clock::now())));
  }
  readers.clear();
  auto st = server.stats();
  server.stop();
  std::printf("%-44s %10s %10s %10s %10s\n", "channel", "published", "throttled", "sent", "dropped");
  for (const auto& c : st.channels)
    if (c.published > 0)
      std::printf("%-44s %10llu %10llu %10llu %10llu\n", c.topic.c_str(), static_cast<unsigned long long>(c.published),
                  static_cast<unsigned long long>(c.throttled), static_cast<unsigned long long>(c.sent),
                  static_cast<unsigned long long>(c.dropped));
  if (!last_metrics.empty()) std::printf("last metrics: %s\n", last_metrics.c_str());
  std::printf("%llu WebSocket clients (%llu disconnected for reading nothing), %llu page requests\n",
              static_cast<unsigned long long>(st.connections), static_cast<unsigned long long>(st.stalled),
              static_cast<unsigned long long>(st.http_requests));
  if (st.latency_samples > 0)
    std::printf("latency from publication to the socket: median %.3f ms, p99 %.3f ms (%llu messages)\n",
                st.latency_p50_ms, st.latency_p99_ms, static_cast<unsigned long long>(st.latency_samples));
  return swarm::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Watch the swarm live: every topic over the Foxglove WebSocket protocol (foxglove.websocket.v1; "
      "cdr messages, omgidl schemas, as in our MCAP files), a scene of the arena (foxglove.SceneUpdate), "
      "match metrics, and a page on the same port that draws the arena in a browser. Binds 127.0.0.1 "
      "unless --address says otherwise. Works as well on `swarm replay` of a recording.",
      "swarm view"};
  Options o;
  app.add_option("--port", o.port, "TCP port of the WebSocket server and the page (0: any free one)")
      ->check(swarm::cli::in_range(swarm::limits::kPort))
      ->capture_default_str();
  app.add_option("--address", o.address,
                 "address to listen on: an IP address, or a network interface's name for its IPv4 address")
      ->capture_default_str();
  app.add_option("--max-rate", o.max_rates,
                 "TOPIC=HZ: forward at most HZ messages a second of TOPIC (every partition), e.g. "
                 "swarm/camera/image=2; repeatable");
  app.add_option("--partition", o.partitions, "partitions to read per-team topics in (as swarm record)")
      ->capture_default_str();
  app.add_option("--scene-rate", o.scene_rate_hz, "scene and metrics messages per second")
      ->check(swarm::cli::in_range(swarm::limits::kRateHz))
      ->capture_default_str();
  app.add_option("--queue", o.queue, "per client and channel: messages queued before the oldest is dropped")
      ->check(swarm::cli::in_range(swarm::limits::kQueueMessages))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(swarm::cli::in_range(swarm::limits::kDurationS));
  app.add_option("--scenario", o.scenario.file,
                 "the arena drawn in the scene (default: deploy/scenarios/paper-3v3.yaml)");
  swarm::cli::add_dds_flags(app, o.dds);
  swarm::cli::add_log_flag(app, o.log_level);
  return swarm::cli::run(app, argc, argv, [&]() -> int {
    swarm::cli::setup_logging(o.log_level);
    return run_view(o);
  });
}
