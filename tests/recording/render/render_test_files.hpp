// Test helpers for the renderer: a temporary folder, and synthetic recordings written with
// the MCAP writer (poses, PFSM states, combat events, match status on their real topics).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "swarm/mcap/writer.hpp"
#include "swarm/msg/agent.hpp"
#include "swarm/msg/cdr.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/msg/type_support.hpp"
#include "swarm/msg/world.hpp"
#include "support/temp_files.hpp"

namespace swarm::render::test {

using swarm::test::read_all;
using swarm::test::TempDir;
using swarm::test::write_all;

// Writes messages of several types onto their topics; log times in ns from 1e18.
class RecordingWriter {
 public:
  static constexpr std::uint64_t kT0 = 1'000'000'000'000'000'000ull;

  explicit RecordingWriter(const std::string& path, mcap::WriterOptions o = {}) : w_(path, o) {}

  template <class T>
  void add(std::string_view topic, double t_s, const T& m) {
    auto key = std::string(topic);
    auto it = channels_.find(key);
    if (it == channels_.end()) {
      const auto& ts = msg::type_support<T>();
      std::string idl = ts.idl();
      auto schema = w_.add_schema(ts.name, "omgidl", {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
      it = channels_.emplace(key, w_.add_channel(schema, topic, "cdr", {{"partition", ""}})).first;
    }
    std::vector<std::uint8_t> bytes;
    ASSERT_EQ(msg::cdr::encode(m, bytes), "");
    mcap::Message msg;
    msg.channel_id = it->second;
    msg.sequence = ++sequence_;
    msg.log_time_ns = kT0 + static_cast<std::uint64_t>(t_s * 1e9);
    msg.publish_time_ns = msg.log_time_ns;
    msg.data = bytes;
    w_.write(msg);
  }
  void close() { w_.close(); }

 private:
  mcap::Writer w_;
  std::map<std::string, std::uint16_t> channels_;
  std::uint32_t sequence_ = 0;
};

inline msg::VehiclePose pose(std::uint16_t id, msg::Team team, float x, float y, float yaw = 0) {
  msg::VehiclePose p;
  p.vehicle_id = id;
  p.team = team;
  p.motion = {x, y, 0, 0};
  p.yaw_rad = yaw;
  return p;
}

inline msg::AgentState agent_state(std::uint16_t id, msg::Team team, msg::PfsmState s, bool alive = true) {
  msg::AgentState a;
  a.vehicle_id = id;
  a.team = team;
  a.state = s;
  a.alive = alive;
  return a;
}

inline msg::CombatEvent event(msg::CombatEventKind kind, std::uint16_t shooter, std::uint16_t target,
                              std::uint32_t match = 1) {
  msg::CombatEvent e;
  e.match_id = match;
  e.kind = kind;
  e.shooter_id = shooter;
  e.target_id = target;
  return e;
}

// A 4 s match: red 1 and blue 2 move, 1 shoots and kills 2 at 2.0 s; both have PFSM states
// (1: search -> track at 1 s -> support at 3 s; 2: search -> escape at 1.5 s -> dead at 2 s).
inline void write_duel(const std::string& path, bool with_states = true, mcap::WriterOptions o = {}) {
  RecordingWriter w(path, o);
  using msg::PfsmState;
  using msg::Team;
  for (int i = 0; i <= 40; ++i) {
    double t = i * 0.1;
    w.add("swarm/mocap/pose", t, pose(1, Team::red, 2.0f + 0.1f * static_cast<float>(i), 5.0f));
    w.add("swarm/mocap/pose", t, pose(2, Team::blue, 12.0f, 5.0f, 3.14f));
    msg::MatchStatus st;
    st.match_id = 1;
    st.phase = i < 40 ? msg::MatchPhase::running : msg::MatchPhase::finished;
    st.outcome = i < 40 ? msg::MatchOutcome::none : msg::MatchOutcome::red_win;
    st.tick = static_cast<std::uint32_t>(i);
    st.sim_time_s = t;
    st.red_alive = 1;
    st.blue_alive = t < 2.0 ? 1 : 0;
    st.scenario = "paper-3v3";
    w.add("swarm/world/status", t, st);
    if (with_states) {
      w.add("swarm/agent/state", t,
            agent_state(1, Team::red, t < 1.0 ? PfsmState::search : t < 3.0 ? PfsmState::track : PfsmState::support));
      w.add("swarm/agent/state", t,
            agent_state(2, Team::blue, t < 1.5 ? PfsmState::search : PfsmState::escape, t < 2.0));
    }
    if (i == 20) {
      w.add("swarm/world/event", t, event(msg::CombatEventKind::shot, 1, 2));
      w.add("swarm/world/event", t, event(msg::CombatEventKind::hit, 1, 2));
      w.add("swarm/world/event", t, event(msg::CombatEventKind::kill, 1, 2));
    }
  }
  w.close();
}

}  // namespace swarm::render::test
