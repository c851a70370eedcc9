// The topic table: every topic the system uses, its type and its QoS, named once.
#pragma once

#include <span>
#include <string_view>

#include "swarm/dds/qos.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::dds {

struct TopicInfo {
  std::string_view name;
  const msg::TypeSupport* type;
  Qos qos;
  bool per_team;                 // published in the team's partition ("red" / "blue")
  std::string_view description;
  // Not a team topic, but agents publish it in their team's partition (so that DDS
  // Security can keep a team to its own commands and states); others (scripted vehicles,
  // tests) use the default partition. The recorder records it in both.
  bool also_in_team_partitions = false;
};

namespace topic {
inline constexpr std::string_view kMocapPose = "swarm/mocap/pose";
inline constexpr std::string_view kPerceptionPose = "swarm/perception/pose";
inline constexpr std::string_view kDetections = "swarm/sensor/detections";
inline constexpr std::string_view kVelocityCmd = "swarm/cmd/velocity";
inline constexpr std::string_view kFireCmd = "swarm/cmd/fire";
inline constexpr std::string_view kAgentState = "swarm/agent/state";
inline constexpr std::string_view kObservation = "swarm/agent/observation";
inline constexpr std::string_view kTeamSignal = "swarm/team/signal";
inline constexpr std::string_view kTransition = "swarm/decision/transition";
inline constexpr std::string_view kMatchStatus = "swarm/world/status";
inline constexpr std::string_view kCombatEvent = "swarm/world/event";
inline constexpr std::string_view kSimClock = "swarm/sim/clock";
inline constexpr std::string_view kCameraImage = "swarm/camera/image";
}  // namespace topic

std::span<const TopicInfo> topics();
const TopicInfo* find_topic(std::string_view name);

}  // namespace swarm::dds
