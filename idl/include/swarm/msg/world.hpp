// Plain C++ mirrors of idl/msg/World.idl.
#pragma once

#include "swarm/msg/common.hpp"

namespace swarm::msg {

enum class MatchPhase : std::uint32_t { waiting, running, finished };
enum class MatchOutcome : std::uint32_t { none, red_win, blue_win, draw };
enum class CombatEventKind : std::uint32_t { shot, hit, miss, kill, shot_rejected };
constexpr std::array<std::string_view, 3> kMatchPhaseLabels{"PHASE_WAITING", "PHASE_RUNNING",
                                                            "PHASE_FINISHED"};
constexpr std::array<std::string_view, 4> kMatchOutcomeLabels{
    "OUTCOME_NONE", "OUTCOME_RED_WIN", "OUTCOME_BLUE_WIN", "OUTCOME_DRAW"};
constexpr std::array<std::string_view, 5> kCombatEventKindLabels{
    "EVENT_SHOT", "EVENT_HIT", "EVENT_MISS", "EVENT_KILL", "EVENT_SHOT_REJECTED"};
constexpr std::span<const std::string_view> labels(MatchPhase) { return kMatchPhaseLabels; }
constexpr std::string_view idl_name(MatchPhase) { return "MatchPhase"; }
constexpr std::span<const std::string_view> labels(MatchOutcome) { return kMatchOutcomeLabels; }
constexpr std::string_view idl_name(MatchOutcome) { return "MatchOutcome"; }
constexpr std::span<const std::string_view> labels(CombatEventKind) {
  return kCombatEventKindLabels;
}
constexpr std::string_view idl_name(CombatEventKind) { return "CombatEventKind"; }

struct MatchStatus {
  static constexpr std::string_view idl_name = "swarm_idl::MatchStatus";
  std::uint32_t match_id = 0;
  std::uint64_t seed = 0;
  MatchPhase phase = MatchPhase::waiting;
  MatchOutcome outcome = MatchOutcome::none;
  std::uint32_t tick = 0;
  double sim_time_s = 0;
  std::uint16_t red_alive = 0;
  std::uint16_t blue_alive = 0;
  std::uint64_t world_hash = 0;
  std::string scenario;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("match_id", m.match_id);
    v.field("seed", m.seed);
    v.field("phase", m.phase);
    v.field("outcome", m.outcome);
    v.field("tick", m.tick);
    v.field("sim_time_s", m.sim_time_s);
    v.field("red_alive", m.red_alive);
    v.field("blue_alive", m.blue_alive);
    v.field("world_hash", m.world_hash);
    v.field("scenario", m.scenario, Bound{64});
  }
  bool operator==(const MatchStatus&) const = default;
};

struct CombatEvent {
  static constexpr std::string_view idl_name = "swarm_idl::CombatEvent";
  std::uint32_t match_id = 0;
  std::uint32_t tick = 0;
  CombatEventKind kind = CombatEventKind::shot;
  std::uint16_t shooter_id = 0;
  std::uint16_t target_id = 0;
  std::string reason;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("match_id", m.match_id);
    v.field("tick", m.tick);
    v.field("kind", m.kind);
    v.field("shooter_id", m.shooter_id);
    v.field("target_id", m.target_id);
    v.field("reason", m.reason, Bound{64});
  }
  bool operator==(const CombatEvent&) const = default;
};

// Lockstep (SimClock::lockstep): how long an agent waits at a tick for what it needs (a
// teammate's report, its sensors, the command center's P, the tick's combat events) before it
// decides without it. A match whose commands come this late most of the time has stalled.
inline constexpr double kLockstepWaitS = 0.3;

struct SimClock {
  static constexpr std::string_view idl_name = "swarm_idl::SimClock";
  std::uint32_t match_id = 0;
  std::uint32_t tick = 0;
  double sim_time_s = 0;
  float dt_s = 0;
  bool lockstep = false;
  std::uint32_t events_total = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("match_id", m.match_id);
    v.field("tick", m.tick);
    v.field("sim_time_s", m.sim_time_s);
    v.field("dt_s", m.dt_s);
    v.field("lockstep", m.lockstep);
    v.field("events_total", m.events_total);
  }
  bool operator==(const SimClock&) const = default;
};

}  // namespace swarm::msg
