#include "swarm/render/replay.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "swarm/core/error.hpp"
#include "swarm/msg/cdr.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::render {
namespace {

constexpr std::string_view kStateTopic = "swarm/agent/state";
constexpr std::string_view kEventTopic = "swarm/world/event";
constexpr std::string_view kStatusTopic = "swarm/world/status";
constexpr std::string_view kClockTopic = "swarm/sim/clock";

enum class Kind { pose, state, event, status, clock };

std::string_view schema_for(Kind k) {
  switch (k) {
    case Kind::pose: return msg::VehiclePose::idl_name;
    case Kind::state: return msg::AgentState::idl_name;
    case Kind::event: return msg::CombatEvent::idl_name;
    case Kind::status: return msg::MatchStatus::idl_name;
    case Kind::clock: return msg::SimClock::idl_name;
  }
  return {};
}

// The latest element at or before t (sequences are in log-time order), or nullptr.
template <class T>
const Timed<T>* latest(const std::vector<Timed<T>>& v, std::uint64_t t_ns) {
  auto it = std::upper_bound(v.begin(), v.end(), t_ns,
                             [](std::uint64_t t, const Timed<T>& e) { return t < e.log_time_ns; });
  return it == v.begin() ? nullptr : &*std::prev(it);
}

}  // namespace

std::uint64_t Replay::first_poses_ns(double window_s) const {
  std::vector<std::uint64_t> firsts;
  for (const auto& [id, p] : poses)
    if (!p.empty()) firsts.push_back(p.front().log_time_ns);
  if (firsts.empty()) return start_ns;
  std::sort(firsts.begin(), firsts.end());
  const auto limit = firsts.front() + static_cast<std::uint64_t>(std::max(0.0, window_s) * 1e9);
  return *std::prev(std::upper_bound(firsts.begin(), firsts.end(), limit));
}

TimeBase parse_time_base(const std::string& text, const std::string& flag) {
  if (text == "sim") return TimeBase::sim;
  if (text == "log") return TimeBase::log;
  throw Error(fmt::format("{} {}: expected sim or log", flag, text));
}

std::string_view to_string(TimeBase b) { return b == TimeBase::sim ? "sim" : "log"; }

namespace {

// A tick of the simulation as recorded: a SimClock, or (without any) a MatchStatus.
struct TickPoint {
  std::uint64_t log_ns;
  std::uint32_t match, tick;
  double sim_s;
  double dt_s;  // < 0: not recorded (MatchStatus): from the spacing of the ticks
};

std::vector<TickPoint> tick_points(const Replay& r) {
  std::vector<TickPoint> out;
  if (!r.clocks.empty())
    for (const auto& c : r.clocks) out.push_back({c.log_time_ns, c.msg.match_id, c.msg.tick, c.msg.sim_time_s, c.msg.dt_s});
  else
    for (const auto& st : r.statuses) out.push_back({st.log_time_ns, st.msg.match_id, st.msg.tick, st.msg.sim_time_s, -1});
  return out;
}

}  // namespace

TimeAxis::TimeAxis(const Replay& replay, TimeBase base)
    : base_(base), start_ns_(replay.start_ns), end_ns_(replay.end_ns) {
  if (base == TimeBase::log) {
    span_s_ = replay.duration_s();
    return;
  }
  const auto points = tick_points(replay);
  if (points.empty())
    throw Error(fmt::format("{}: no SimClock (swarm/sim/clock) or MatchStatus (swarm/world/status) recorded: no sim "
                            "time to follow (use log time)",
                            replay.source));
  double offset = 0, step = 0;  // where the current match's sim time 0 is on the axis; a tick's length
  const TickPoint* prev = nullptr;
  for (const auto& p : points) {
    if (prev && p.match == prev->match && p.tick == prev->tick) continue;  // a resend
    if (!prev) {
      offset = -p.sim_s;  // the axis starts at the first recorded tick
    } else if (p.match != prev->match || p.sim_s < prev->sim_s) {
      offset = clock_s_.back() + step - p.sim_s;  // a new match starts where the last one ended
    } else if (p.dt_s < 0 && p.tick > prev->tick) {
      step = (p.sim_s - prev->sim_s) / (p.tick - prev->tick);
    }
    if (p.dt_s >= 0) step = p.dt_s;
    clock_ns_.push_back(p.log_ns);
    clock_s_.push_back(clock_s_.empty() ? offset + p.sim_s : std::max(offset + p.sim_s, clock_s_.back()));
    prev = &p;
  }
  span_s_ = clock_s_.back() + step;
}

double TimeAxis::at(std::uint64_t log_ns) const {
  if (base_ == TimeBase::log) return log_ns <= start_ns_ ? 0.0 : static_cast<double>(log_ns - start_ns_) * 1e-9;
  auto it = std::upper_bound(clock_ns_.begin(), clock_ns_.end(), log_ns);
  return it == clock_ns_.begin() ? 0.0 : clock_s_[static_cast<std::size_t>(it - clock_ns_.begin()) - 1];
}

std::uint64_t TimeAxis::log_at(double t_s) const {
  if (base_ == TimeBase::log)
    return start_ns_ + static_cast<std::uint64_t>(std::llround(std::max(0.0, t_s) * 1e9));
  // A microsecond of slack: a frame time on a tick (k / fps) shows that tick despite rounding
  // (the clock's dt is a float).
  auto it = std::upper_bound(clock_s_.begin(), clock_s_.end(), t_s + 1e-6);
  if (it == clock_s_.begin()) return clock_ns_.front();
  const auto next = static_cast<std::size_t>(it - clock_s_.begin());  // the first clock after t_s
  return next < clock_ns_.size() ? std::max(clock_ns_[next - 1], clock_ns_[next] - 1) : end_ns_;
}

std::string Replay::scenario_name() const { return statuses.empty() ? "" : statuses.back().msg.scenario; }

Replay load_replay(const std::string& path, const LoadOptions& options) {
  mcap::Reader reader(path);  // throws for a missing file, not MCAP, no Header
  Replay r;
  r.source = path;

  std::map<std::uint16_t, Kind> kinds;  // channel id -> what it carries
  bool pose_channel = false;
  auto classify = [&](const mcap::Channel& c, const mcap::Schema* schema) -> const Kind* {
    auto it = kinds.find(c.id);
    if (it != kinds.end()) return &it->second;
    std::optional<Kind> k;
    if (c.topic == options.pose_topic) k = Kind::pose;
    else if (c.topic == kStateTopic) k = Kind::state;
    else if (c.topic == kEventTopic) k = Kind::event;
    else if (c.topic == kStatusTopic) k = Kind::status;
    else if (c.topic == kClockTopic) k = Kind::clock;
    if (!k) return nullptr;
    if (c.message_encoding != "cdr")
      throw Error(fmt::format("{}: channel {} on topic '{}' has message encoding '{}', expected 'cdr'", path, c.id,
                              c.topic, c.message_encoding));
    if (schema && schema->name != schema_for(*k))
      throw Error(fmt::format("{}: topic '{}' carries type '{}', expected '{}'", path, c.topic, schema->name,
                              schema_for(*k)));
    if (*k == Kind::pose) pose_channel = true;
    return &kinds.emplace(c.id, *k).first->second;
  };

  // Refuse early, before decoding anything, when the pose topic is not in the file at all.
  // (A cut-off file may know only some of its channels before read_messages; so this check
  // runs only on a file with a summary.)
  if (reader.has_summary()) {
    std::set<std::string> topics;
    for (const auto& [id, c] : reader.channels()) topics.insert(c.topic);
    if (!topics.count(options.pose_topic)) {
      std::string list;
      for (const auto& t : topics) list += (list.empty() ? "" : ", ") + t;
      throw Error(fmt::format("{}: no channel on topic '{}' (--pose-topic); the file has: {}", path,
                              options.pose_topic, list.empty() ? "no channels" : list));
    }
  }

  bool first = true;
  auto note_error = [&](const std::string& e, const mcap::Channel& c) {
    ++r.undecodable;
    if (r.first_decode_error.empty()) r.first_decode_error = fmt::format("topic '{}': {}", c.topic, e);
  };
  auto status = reader.read_messages(mcap::ReadOrder::log_time, [&](const mcap::MessageView& v) {
    const auto t = v.message.log_time_ns;
    if (first) r.start_ns = t, first = false;
    r.start_ns = std::min(r.start_ns, t);
    r.end_ns = std::max(r.end_ns, t);
    const Kind* k = classify(v.channel, v.schema);
    if (!k) return true;
    auto decode_into = [&](auto& out) {
      out.log_time_ns = t;
      std::string e = msg::cdr::decode(v.message.data, out.msg);
      if (!e.empty()) note_error(e, v.channel);
      return e.empty();
    };
    switch (*k) {
      case Kind::pose: {
        Timed<msg::VehiclePose> p;
        if (decode_into(p)) r.poses[p.msg.vehicle_id].push_back(std::move(p));
        break;
      }
      case Kind::state: {
        Timed<msg::AgentState> s;
        if (decode_into(s)) r.states[s.msg.vehicle_id].push_back(std::move(s));
        break;
      }
      case Kind::event: {
        Timed<msg::CombatEvent> e;
        if (decode_into(e)) r.events.push_back(std::move(e));
        break;
      }
      case Kind::status: {
        Timed<msg::MatchStatus> s;
        if (decode_into(s)) r.statuses.push_back(std::move(s));
        break;
      }
      case Kind::clock: {
        Timed<msg::SimClock> c;
        if (decode_into(c)) r.clocks.push_back(std::move(c));
        break;
      }
    }
    return true;
  });
  r.read_status = status;
  if (!status.ok && !options.allow_truncated)
    throw Error(fmt::format("{} (after {} complete messages; --allow-truncated renders them, "
                            "`swarm record --recover` rescues the file)",
                            status.message, status.messages));
  if (!pose_channel) {
    std::set<std::string> topics;
    for (const auto& [id, c] : reader.channels()) topics.insert(c.topic);
    std::string list;
    for (const auto& t : topics) list += (list.empty() ? "" : ", ") + t;
    throw Error(fmt::format("{}: no channel on topic '{}' (--pose-topic); the file has: {}", path, options.pose_topic,
                            list.empty() ? "no channels" : list));
  }
  if (r.poses.empty())
    throw Error(fmt::format("{}: no pose on topic '{}' could be decoded{}", path, options.pose_topic,
                            r.first_decode_error.empty() ? "" : " (" + r.first_decode_error + ")"));
  return r;
}

std::string_view state_short_name(msg::PfsmState s) {
  switch (s) {
    case msg::PfsmState::search: return "SRCH";
    case msg::PfsmState::track: return "TRCK";
    case msg::PfsmState::escape: return "ESC";
    case msg::PfsmState::cooperate: return "COOP";
    case msg::PfsmState::support: return "SUPP";
  }
  return "?";
}

std::string_view state_name(msg::PfsmState s) {
  switch (s) {
    case msg::PfsmState::search: return "search";
    case msg::PfsmState::track: return "track";
    case msg::PfsmState::escape: return "escape";
    case msg::PfsmState::cooperate: return "cooperate";
    case msg::PfsmState::support: return "support";
  }
  return "?";
}

Snapshot snapshot_at(const Replay& replay, std::uint64_t t_ns, double shot_fade_s) {
  Snapshot s;
  s.recording_time_s = t_ns >= replay.start_ns ? static_cast<double>(t_ns - replay.start_ns) * 1e-9
                                               : -static_cast<double>(replay.start_ns - t_ns) * 1e-9;
  const auto* status = latest(replay.statuses, t_ns);
  const auto* clock = latest(replay.clocks, t_ns);
  if (status) s.status = status->msg;
  if (clock) {
    s.sim_time_s = clock->msg.sim_time_s;
    s.tick = clock->msg.tick;
  } else if (status) {
    s.sim_time_s = status->msg.sim_time_s;
    s.tick = status->msg.tick;
  }
  // The current match: that of the newest of the two (events of earlier matches are stale).
  std::optional<std::uint32_t> match;
  if (status && (!clock || status->log_time_ns >= clock->log_time_ns)) match = status->msg.match_id;
  else if (clock) match = clock->msg.match_id;

  std::set<std::uint16_t> killed;
  const std::uint64_t fade_ns = static_cast<std::uint64_t>(std::max(0.0, shot_fade_s) * 1e9);
  std::vector<const Timed<msg::CombatEvent>*> shots;
  for (const auto& e : replay.events) {
    if (e.log_time_ns > t_ns) break;
    if (match && e.msg.match_id != *match) continue;
    if (e.msg.kind == msg::CombatEventKind::kill) killed.insert(e.msg.target_id);
    if (e.msg.kind == msg::CombatEventKind::shot && t_ns - e.log_time_ns <= fade_ns) shots.push_back(&e);
  }

  for (const auto& [id, poses] : replay.poses) {
    const auto* p = latest(poses, t_ns);
    if (!p) continue;
    VehicleView v;
    v.id = id;
    v.team = p->msg.team;
    v.x_m = p->msg.motion.x_m;
    v.y_m = p->msg.motion.y_m;
    v.yaw_rad = p->msg.yaw_rad;
    v.alive = !killed.count(id);
    if (auto it = replay.states.find(id); it != replay.states.end())
      if (const auto* st = latest(it->second, t_ns)) {
        v.state = st->msg.state;
        if (!st->msg.alive) v.alive = false;
      }
    s.vehicles.push_back(v);
  }
  auto find = [&](std::uint16_t id) -> const VehicleView* {
    for (const auto& v : s.vehicles)
      if (v.id == id) return &v;
    return nullptr;
  };
  for (const auto* e : shots) {
    const auto* from = find(e->msg.shooter_id);
    const auto* to = find(e->msg.target_id);
    if (!from || !to) continue;
    s.shots.push_back({e->msg.shooter_id, e->msg.target_id, from->team, from->x_m, from->y_m, to->x_m, to->y_m,
                       static_cast<double>(t_ns - e->log_time_ns) * 1e-9});
  }
  return s;
}

}  // namespace swarm::render
