#include "swarm/dds/topics.hpp"

#include <array>

#include "swarm/msg/messages.hpp"

namespace swarm::dds {

namespace {
// Velocity commands arrive every control tick (20 Hz); after 0.5 s without one the bridge
// brakes the vehicle. P arrives every decision (5 Hz); after 1 s agents use P^t.
constexpr double kVelocityDeadlineS = 0.5;
constexpr double kTransitionDeadlineS = 1.0;
// Every agent reads its own vehicle's pose and detections only: one partition per vehicle
// keeps the others off its socket (without it each agent received N poses and N detection
// lists a tick, N^2 in all).
constexpr std::string_view kPerVehicle = "vehicle/";

template <class T>
const msg::TypeSupport* ts() { return &msg::type_support<T>(); }
}  // namespace

std::span<const TopicInfo> topics() {
  using namespace swarm::msg;
  static const std::array<TopicInfo, 18> table{{
      {topic::kMocapPose, ts<VehiclePose>(), qos::telemetry(), false,
       "motion-capture pose of each vehicle", kPerVehicle},
      {topic::kPerceptionPose, ts<VehiclePose>(), qos::telemetry(), false,
       "camera (AprilTag) pose of each vehicle", kPerVehicle},
      {topic::kDetections, ts<Detections>(), qos::telemetry(), false,
       "vehicles each observer sees", kPerVehicle},
      {topic::kVelocityCmd, ts<VelocityCommand>(), qos::with_deadline(qos::telemetry(), kVelocityDeadlineS),
       false, "velocity set-point per vehicle", {}, true},
      {topic::kFireCmd, ts<FireCommand>(), qos::command(), false, "missile launches", {}, true},
      {topic::kAgentState, ts<AgentState>(), qos::state(), true, "each agent's PFSM state"},
      // Keep-last: a slow reader never holds the relay back (a teammate keeps the newest two
      // reports of each); transient local: a reader that matches late gets the recent batches.
      {topic::kTeamStates, ts<TeamStates>(), [] { auto q = qos::state(); q.depth = 8; return q; }(), true,
       "a team's agent states, gathered by the team relay"},
      {topic::kObservation, ts<Observation>(), qos::command(), true,
       "the network's input window per agent"},
      {topic::kTeamSignal, ts<TeamSignal>(), qos::command(), true, "help requests and answers"},
      {topic::kTransition, ts<TransitionMatrix>(), qos::with_deadline(qos::state(), kTransitionDeadlineS),
       true, "PFSM transition matrix P per agent"},
      {topic::kMatchStatus, ts<MatchStatus>(), qos::state(), false, "match phase and outcome"},
      {topic::kCombatEvent, ts<CombatEvent>(), qos::event(), false, "shots, hits, kills"},
      {topic::kSimClock, ts<SimClock>(), [] { auto q = qos::command(); q.depth = 1; return q; }(),
       false, "simulation tick"},
      {topic::kCameraImage, ts<CameraFrame>(), qos::telemetry(), false, "camera frames"},
      // Distributed training (command_center/: swarm train --workers, swarm rollout).
      {topic::kTrainModel, ts<ModelChunk>(), qos::state(), false, "the learner's network, in chunks"},
      {topic::kTrainWorker, ts<WorkerStatus>(), qos::state(), false, "rollout workers' heartbeats"},
      {topic::kTrainOrder, ts<RolloutOrder>(), qos::state(), false, "the matches each worker is to play"},
      {topic::kTrainTrajectory, ts<Trajectory>(), qos::command(), false, "one agent's decisions in an ordered match"},
  }};
  return table;
}

const TopicInfo* find_topic(std::string_view name) {
  for (const auto& t : topics())
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<TopicChannel> topic_channels(std::span<const TopicInfo* const> topics,
                                         std::span<const std::string> partitions) {
  std::vector<TopicChannel> out;
  for (const auto* t : topics) {
    if (!t->per_team) out.push_back({t, ""});
    if (t->per_team || t->also_in_team_partitions)
      for (const auto& p : partitions) out.push_back({t, p});
  }
  return out;
}

std::string instance_partition(const TopicInfo& t, const msg::KeyHash& key) {
  // The key stream is big-endian XCDR1 (swarm/msg/type_support.hpp); per-instance topics
  // have one integer key of at most 8 bytes (checked by topics_test).
  std::uint64_t id = 0;
  for (std::uint32_t i = 0; i < t.type->key_bytes && i < 8; ++i) id = id << 8 | key[i];
  return std::string(t.instance_partition) + std::to_string(id);
}

std::string instance_partition_pattern(const TopicInfo& t) { return std::string(t.instance_partition) + "*"; }

}  // namespace swarm::dds
