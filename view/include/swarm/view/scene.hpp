// What `swarm view` derives from the topics for people to watch: a scene of the arena in
// Foxglove's own schema (foxglove.SceneUpdate, JSON encoding: arena and obstacles, vehicles
// with heading, detection circles and attack sectors, PFSM state labels, shots), and a small
// metrics message for a Plot panel. Pure functions of a scenario and a render::Snapshot (the
// same snapshot `swarm render` draws), no DDS, no I/O.
#pragma once

#include <cstdint>
#include <string>

#include "swarm/render/replay.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::view {

inline constexpr std::string_view kSceneTopic = "swarm/view/scene";
inline constexpr std::string_view kMetricsTopic = "swarm/view/metrics";
inline constexpr std::string_view kStatusTopic = "swarm/view/status";

// Counts over the current match, kept by the caller from the streams.
struct MatchCounts {
  std::uint64_t shots = 0, kills = 0;
  std::uint64_t switches = 0;  // PFSM state changes, every agent
  double agent_minutes = 0;    // agents' sim time seen, for switches per agent-minute
};

// A foxglove.SceneUpdate: deletes everything, then sends every entity (frame "arena").
std::string scene_update_json(const sim::Scenario& s, const render::Snapshot& snapshot, std::uint64_t time_ns);
// {"tick", "sim_time_s", "red_alive", "blue_alive", "shots", "kills", "switches_per_min"}.
std::string metrics_json(const render::Snapshot& snapshot, const MatchCounts& counts);

// The JSON Schemas advertised with the two channels (the fields these messages carry).
std::string scene_update_schema();
std::string metrics_schema();

}  // namespace swarm::view
