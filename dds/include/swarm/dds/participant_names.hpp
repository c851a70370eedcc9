// The DDS participant names of the project's processes: each announces its own, and an agent
// tells from the names discovery has seen whether the bridge and its teammates are there.
#pragma once

#include <string>
#include <string_view>

namespace swarm::dds::participant_name {

inline constexpr std::string_view kBridge = "swarm-bridge";
inline constexpr std::string_view kRelay = "swarm-relay";
inline std::string agent(int id) { return "swarm-agent-" + std::to_string(id); }

}  // namespace swarm::dds::participant_name
