// Quality of service, vendor-neutral, and the presets every topic uses. The topic table
// (swarm/dds/topics.hpp) names a preset per topic; nothing else spells out QoS.
#pragma once

#include <string>

namespace swarm::dds {

struct Qos {
  enum class Reliability { best_effort, reliable };
  enum class Durability { volatile_, transient_local };

  Reliability reliability = Reliability::best_effort;
  Durability durability = Durability::volatile_;
  int depth = 1;                   // keep last `depth` per instance; 0 keeps all
  double deadline_s = 0;           // 0: no deadline
  double liveliness_lease_s = 0;   // 0: infinite lease (automatic liveliness)

  bool operator==(const Qos&) const = default;
};

namespace qos {
// Sensor streams: the newest sample is all that matters (poses, detections, images).
Qos telemetry();
// Commands that must all arrive, in order (fire commands).
Qos command();
// The latest state of something, delivered to late joiners (agent state).
Qos state();
// A short history a late joiner must see too (match status, combat events).
Qos event();
// `base` with a deadline (the writer promises, the reader expects, a sample this often).
Qos with_deadline(Qos base, double deadline_s);
}  // namespace qos

std::string describe(const Qos& q);

}  // namespace swarm::dds
