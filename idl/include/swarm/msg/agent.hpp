// Plain C++ mirrors of idl/msg/Agent.idl.
#pragma once

#include "swarm/msg/common.hpp"

namespace swarm::msg {

struct Sighting {
  static constexpr std::string_view idl_name = "swarm_idl::Sighting";
  std::uint16_t vehicle_id = 0;
  Motion2D motion;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("vehicle_id", m.vehicle_id);
    v.field("motion", m.motion);
  }
  bool operator==(const Sighting&) const = default;
};

struct AgentState {
  static constexpr std::string_view idl_name = "swarm_idl::AgentState";
  std::uint16_t vehicle_id = 0;
  Team team = Team::red;
  PfsmState state = PfsmState::search;
  PfsmState previous_state = PfsmState::search;
  Motion2D motion;
  float yaw_rad = 0;
  std::uint8_t missiles_left = 0;
  bool alive = false;
  bool has_target = false;
  std::uint16_t target_id = 0;
  std::string decider;
  std::uint32_t tick = 0;
  std::int64_t stamp_ns = 0;
  std::vector<Sighting> enemies_seen;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("vehicle_id", m.vehicle_id);
    v.field("team", m.team);
    v.field("state", m.state);
    v.field("previous_state", m.previous_state);
    v.field("motion", m.motion);
    v.field("yaw_rad", m.yaw_rad);
    v.field("missiles_left", m.missiles_left);
    v.field("alive", m.alive);
    v.field("has_target", m.has_target);
    v.field("target_id", m.target_id);
    v.field("decider", m.decider, Bound{16});
    v.field("tick", m.tick);
    v.field("stamp_ns", m.stamp_ns);
    v.field("enemies_seen", m.enemies_seen, Bound{16});
  }
  bool operator==(const AgentState&) const = default;
};

struct TeamStates {
  static constexpr std::string_view idl_name = "swarm_idl::TeamStates";
  static constexpr std::uint32_t kMaxStates = 128;
  Team team = Team::red;
  std::uint32_t batch = 0;
  std::vector<AgentState> states;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("team", m.team);
    v.field("batch", m.batch);
    v.field("states", m.states, Bound{kMaxStates});
  }
  bool operator==(const TeamStates&) const = default;
};

struct ObservationStep {
  static constexpr std::string_view idl_name = "swarm_idl::ObservationStep";
  Motion2D motion;
  PfsmState state = PfsmState::search;
  float time_s = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("motion", m.motion);
    v.field("state", m.state);
    v.field("time_s", m.time_s);
  }
  bool operator==(const ObservationStep&) const = default;
};

struct TrackWindow {
  static constexpr std::string_view idl_name = "swarm_idl::TrackWindow";
  std::uint16_t vehicle_id = 0;
  std::vector<ObservationStep> window;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("vehicle_id", m.vehicle_id);
    v.field("window", m.window, Bound{32});
  }
  bool operator==(const TrackWindow&) const = default;
};

struct Observation {
  static constexpr std::string_view idl_name = "swarm_idl::Observation";
  std::uint16_t vehicle_id = 0;
  Team team = Team::red;
  std::uint32_t tick = 0;
  std::uint8_t missiles_left = 0;
  PfsmState state = PfsmState::search;
  std::array<float, 25> template_p{};
  std::array<float, 8> conditions{};
  std::vector<ObservationStep> own_window;
  std::vector<TrackWindow> teammates;
  std::vector<TrackWindow> enemies;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("vehicle_id", m.vehicle_id);
    v.field("team", m.team);
    v.field("tick", m.tick);
    v.field("missiles_left", m.missiles_left);
    v.field("state", m.state);
    v.field("template_p", m.template_p);
    v.field("conditions", m.conditions);
    v.field("own_window", m.own_window, Bound{32});
    v.field("teammates", m.teammates, Bound{64});
    v.field("enemies", m.enemies, Bound{64});
  }
  bool operator==(const Observation&) const = default;
};

enum class SignalKind : std::uint32_t { help_request, support_answer, cancel };
constexpr std::array<std::string_view, 3> kSignalKindLabels{
    "SIGNAL_HELP_REQUEST", "SIGNAL_SUPPORT_ANSWER", "SIGNAL_CANCEL"};
constexpr std::span<const std::string_view> labels(SignalKind) { return kSignalKindLabels; }
constexpr std::string_view idl_name(SignalKind) { return "SignalKind"; }

struct TeamSignal {
  static constexpr std::string_view idl_name = "swarm_idl::TeamSignal";
  std::uint16_t sender_id = 0;
  Team team = Team::red;
  SignalKind kind = SignalKind::help_request;
  std::uint16_t threat_id = 0;
  std::uint16_t requester_id = 0;
  float x_m = 0;
  float y_m = 0;
  std::uint32_t tick = 0;
  std::int64_t stamp_ns = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("sender_id", m.sender_id);
    v.field("team", m.team);
    v.field("kind", m.kind);
    v.field("threat_id", m.threat_id);
    v.field("requester_id", m.requester_id);
    v.field("x_m", m.x_m);
    v.field("y_m", m.y_m);
    v.field("tick", m.tick);
    v.field("stamp_ns", m.stamp_ns);
  }
  bool operator==(const TeamSignal&) const = default;
};

struct TransitionMatrix {
  static constexpr std::string_view idl_name = "swarm_idl::TransitionMatrix";
  static constexpr int kStates = 5;
  std::uint16_t vehicle_id = 0;
  std::array<float, kStates * kStates> p{};  // row-major P(from, to)
  std::uint32_t model_version = 0;
  std::uint32_t tick = 0;
  std::int64_t stamp_ns = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("vehicle_id", m.vehicle_id);
    v.field("p", m.p);
    v.field("model_version", m.model_version);
    v.field("tick", m.tick);
    v.field("stamp_ns", m.stamp_ns);
  }
  bool operator==(const TransitionMatrix&) const = default;
};

}  // namespace swarm::msg
