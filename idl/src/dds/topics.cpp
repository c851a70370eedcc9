#include "swarm/dds/topics.hpp"

#include <array>

#include "swarm/msg/messages.hpp"

namespace swarm::dds {

namespace {
// Velocity commands arrive every control tick (20 Hz); after 0.5 s without one the bridge
// brakes the vehicle. P arrives every decision (5 Hz); after 1 s agents use P^t.
constexpr double kVelocityDeadlineS = 0.5;
constexpr double kTransitionDeadlineS = 1.0;

template <class T>
const msg::TypeSupport* ts() { return &msg::type_support<T>(); }
}  // namespace

std::span<const TopicInfo> topics() {
  using namespace swarm::msg;
  static const std::array<TopicInfo, 13> table{{
      {topic::kMocapPose, ts<VehiclePose>(), qos::telemetry(), false,
       "motion-capture pose of each vehicle"},
      {topic::kPerceptionPose, ts<VehiclePose>(), qos::telemetry(), false,
       "camera (AprilTag) pose of each vehicle"},
      {topic::kDetections, ts<Detections>(), qos::telemetry(), false,
       "vehicles each observer sees"},
      {topic::kVelocityCmd, ts<VelocityCommand>(), qos::with_deadline(qos::telemetry(), kVelocityDeadlineS),
       false, "velocity set-point per vehicle", true},
      {topic::kFireCmd, ts<FireCommand>(), qos::command(), false, "missile launches", true},
      {topic::kAgentState, ts<AgentState>(), qos::state(), false, "each agent's PFSM state", true},
      {topic::kObservation, ts<Observation>(), qos::telemetry(), true,
       "the network's input window per agent"},
      {topic::kTeamSignal, ts<TeamSignal>(), qos::command(), true, "help requests and answers"},
      {topic::kTransition, ts<TransitionMatrix>(), qos::with_deadline(qos::state(), kTransitionDeadlineS),
       true, "PFSM transition matrix P per agent"},
      {topic::kMatchStatus, ts<MatchStatus>(), qos::state(), false, "match phase and outcome"},
      {topic::kCombatEvent, ts<CombatEvent>(), qos::event(), false, "shots, hits, kills"},
      {topic::kSimClock, ts<SimClock>(), [] { auto q = qos::command(); q.depth = 1; return q; }(),
       false, "simulation tick"},
      {topic::kCameraImage, ts<CameraFrame>(), qos::telemetry(), false, "camera frames"},
  }};
  return table;
}

const TopicInfo* find_topic(std::string_view name) {
  for (const auto& t : topics())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace swarm::dds
