// Every top-level message type, and a type list to iterate over them (tests, tools).
#pragma once

#include <tuple>

#include "swarm/msg/agent.hpp"
#include "swarm/msg/camera.hpp"
#include "swarm/msg/command.hpp"
#include "swarm/msg/sensing.hpp"
#include "swarm/msg/training.hpp"
#include "swarm/msg/world.hpp"

namespace swarm::msg {

using AllMessages = std::tuple<VehiclePose, Detections, VelocityCommand, FireCommand, AgentState,
                               TeamStates, Observation, TeamSignal, TransitionMatrix, MatchStatus,
                               CombatEvent, SimClock, CameraFrame, ModelChunk, WorkerStatus,
                               RolloutOrder, Trajectory>;

}  // namespace swarm::msg
