// Reads back the QoS text that swarm::dds::describe() writes (a channel's "qos" metadata),
// so a file replays topics that are not in this build's topic table with their QoS.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "swarm/dds/qos.hpp"

namespace swarm::mcap {

// The QoS `text` describes, or nullopt with `why` set when it is not describe()'s form.
std::optional<dds::Qos> parse_qos(std::string_view text, std::string* why = nullptr);

}  // namespace swarm::mcap
