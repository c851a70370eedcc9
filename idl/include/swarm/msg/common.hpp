// Plain C++ mirrors of idl/msg/Common.idl. Kept in step with the IDL by tests/idl/idl_drift_test.
#pragma once

#include "swarm/msg/fields.hpp"

namespace swarm::msg {

enum class Team : std::uint32_t { red, blue };
enum class PfsmState : std::uint32_t { search, track, escape, cooperate, support };
enum class PoseSource : std::uint32_t { mocap, camera, sim_truth };

constexpr std::array<std::string_view, 2> kTeamLabels{"TEAM_RED", "TEAM_BLUE"};
constexpr std::array<std::string_view, 5> kPfsmStateLabels{
    "STATE_SEARCH", "STATE_TRACK", "STATE_ESCAPE", "STATE_COOPERATE", "STATE_SUPPORT"};
constexpr std::array<std::string_view, 3> kPoseSourceLabels{"SOURCE_MOCAP", "SOURCE_CAMERA",
                                                            "SOURCE_SIM_TRUTH"};
constexpr std::span<const std::string_view> labels(Team) { return kTeamLabels; }
constexpr std::string_view idl_name(Team) { return "Team"; }
constexpr std::span<const std::string_view> labels(PfsmState) { return kPfsmStateLabels; }
constexpr std::string_view idl_name(PfsmState) { return "PfsmState"; }
constexpr std::span<const std::string_view> labels(PoseSource) { return kPoseSourceLabels; }
constexpr std::string_view idl_name(PoseSource) { return "PoseSource"; }

struct Motion2D {
  static constexpr std::string_view idl_name = "swarm_idl::Motion2D";
  float x_m = 0;
  float y_m = 0;
  float vx_mps = 0;
  float vy_mps = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("x_m", m.x_m);
    v.field("y_m", m.y_m);
    v.field("vx_mps", m.vx_mps);
    v.field("vy_mps", m.vy_mps);
  }
  bool operator==(const Motion2D&) const = default;
};

}  // namespace swarm::msg
