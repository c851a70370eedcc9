// Status events that the DDS layer surfaces from either vendor, and logs.
#pragma once

#include <string>
#include <string_view>

namespace swarm::dds {

enum class EventKind {
  publication_matched,        // a reader matched (or unmatched) this writer
  subscription_matched,       // a writer matched (or unmatched) this reader
  offered_incompatible_qos,   // a reader asked for more than this writer offers
  requested_incompatible_qos, // a writer offers less than this reader asks for
  offered_deadline_missed,    // this writer wrote an instance less often than its deadline
  requested_deadline_missed,  // this reader got an instance less often than its deadline
  liveliness_lost,            // this writer failed to assert its liveliness
  liveliness_changed,         // a matched writer became alive or not alive
  sample_lost,                // the vendor reports samples it never delivered
  sample_rejected,            // the vendor dropped samples (resource limits)
  malformed_sample,           // a sample that does not decode as its type (dropped)
};

std::string_view to_string(EventKind k);

struct Event {
  EventKind kind;
  std::string topic;
  int total = 0;        // running total the vendor reports (e.g. matched count)
  int change = 0;       // change since the last event of this kind
  std::string policy;   // incompatible QoS: the offending policy, e.g. "RELIABILITY"
  std::string detail;   // free text (malformed samples: the decoder's message)
};

}  // namespace swarm::dds
