// The topic table: every topic the system uses, its type and its QoS, named once.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/dds/qos.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::dds {

struct TopicInfo {
  std::string_view name;
  const msg::TypeSupport* type;
  Qos qos;
  bool per_team;                 // published in the team's partition ("red" / "blue")
  std::string_view description;
  // Per-instance topics (keyed, one reader per instance: a vehicle's own pose): each
  // instance travels in a partition of its own, `instance_partition` + the key as a number
  // ("vehicle/3"), so DDS sends a reader only the instance it asked for. "" for the others.
  std::string_view instance_partition = {};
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
inline constexpr std::string_view kTeamStates = "swarm/team/states";
inline constexpr std::string_view kObservation = "swarm/agent/observation";
inline constexpr std::string_view kTeamSignal = "swarm/team/signal";
inline constexpr std::string_view kTransition = "swarm/decision/transition";
inline constexpr std::string_view kMatchStatus = "swarm/world/status";
inline constexpr std::string_view kCombatEvent = "swarm/world/event";
inline constexpr std::string_view kSimClock = "swarm/sim/clock";
inline constexpr std::string_view kCameraImage = "swarm/camera/image";
inline constexpr std::string_view kTrainModel = "swarm/train/model";
inline constexpr std::string_view kTrainWorker = "swarm/train/worker";
inline constexpr std::string_view kTrainOrder = "swarm/train/order";
inline constexpr std::string_view kTrainTrajectory = "swarm/train/trajectory";
}  // namespace topic

std::span<const TopicInfo> topics();
const TopicInfo* find_topic(std::string_view name);

// Where a tool that reads every sample of some topics (the recorder, the live view) reads
// each one: a per-team topic in each of `partitions`; a topic agents also publish in their
// team's partition in the default one and in each of `partitions`; a per-instance topic with
// one reader of every instance (partition ""); the others in the default partition ("").
struct TopicChannel {
  const TopicInfo* topic;
  std::string partition;
};
std::vector<TopicChannel> topic_channels(std::span<const TopicInfo* const> topics,
                                         std::span<const std::string> partitions);

// The partition of one instance of a per-instance topic ("vehicle/3": the key read as a
// big-endian unsigned number), and the pattern that matches every instance ("vehicle/*").
// Both vendors match partitions as POSIX fnmatch patterns; a pattern never matches the
// default partition here (Fast DDS and Cyclone disagree about "*" and "").
std::string instance_partition(const TopicInfo& t, const msg::KeyHash& key);
std::string instance_partition_pattern(const TopicInfo& t);

}  // namespace swarm::dds
