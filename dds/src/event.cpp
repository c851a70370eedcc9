#include "swarm/dds/event.hpp"

namespace swarm::dds {

std::string_view to_string(EventKind k) {
  switch (k) {
    case EventKind::publication_matched: return "publication-matched";
    case EventKind::subscription_matched: return "subscription-matched";
    case EventKind::offered_incompatible_qos: return "offered-incompatible-qos";
    case EventKind::requested_incompatible_qos: return "requested-incompatible-qos";
    case EventKind::offered_deadline_missed: return "offered-deadline-missed";
    case EventKind::requested_deadline_missed: return "requested-deadline-missed";
    case EventKind::liveliness_lost: return "liveliness-lost";
    case EventKind::liveliness_changed: return "liveliness-changed";
    case EventKind::sample_lost: return "sample-lost";
    case EventKind::sample_rejected: return "sample-rejected";
    case EventKind::malformed_sample: return "malformed-sample";
  }
  return "unknown";
}

}  // namespace swarm::dds
