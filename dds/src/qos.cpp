#include "swarm/dds/qos.hpp"

#include <fmt/format.h>

#include "backend.hpp"

namespace swarm::dds {
namespace qos {

Qos telemetry() { return Qos{}; }

Qos command() {
  Qos q;
  q.reliability = Qos::Reliability::reliable;
  q.depth = 0;
  return q;
}

Qos state() {
  Qos q;
  q.reliability = Qos::Reliability::reliable;
  q.durability = Qos::Durability::transient_local;
  q.depth = 1;
  return q;
}

Qos event() {
  Qos q = state();
  q.depth = 64;
  return q;
}

Qos with_deadline(Qos base, double deadline_s) {
  base.deadline_s = deadline_s;
  return base;
}

}  // namespace qos

std::string describe(const Qos& q) {
  std::string s = q.reliability == Qos::Reliability::reliable ? "reliable" : "best-effort";
  s += q.durability == Qos::Durability::transient_local ? ", transient-local" : ", volatile";
  s += q.depth == 0 ? ", keep-all" : fmt::format(", keep-last {}", q.depth);
  if (q.deadline_s > 0) s += fmt::format(", deadline {} s", q.deadline_s);
  if (q.liveliness_lease_s > 0) s += fmt::format(", liveliness lease {} s", q.liveliness_lease_s);
  return s;
}

namespace backend {
std::string policy_name(int id) {
  static constexpr const char* names[] = {
      "INVALID",        "USER_DATA",         "DURABILITY",       "PRESENTATION",
      "DEADLINE",       "LATENCY_BUDGET",    "OWNERSHIP",        "OWNERSHIP_STRENGTH",
      "LIVELINESS",     "TIME_BASED_FILTER", "PARTITION",        "RELIABILITY",
      "DESTINATION_ORDER", "HISTORY",        "RESOURCE_LIMITS",  "ENTITY_FACTORY",
      "WRITER_DATA_LIFECYCLE", "READER_DATA_LIFECYCLE", "TOPIC_DATA", "GROUP_DATA",
      "TRANSPORT_PRIORITY", "LIFESPAN",      "DURABILITY_SERVICE", "DATA_REPRESENTATION",
      "TYPE_CONSISTENCY_ENFORCEMENT"};
  if (id >= 0 && id < static_cast<int>(std::size(names))) return names[id];
  return fmt::format("policy #{}", id);
}
}  // namespace backend

}  // namespace swarm::dds
