// The Cyclone DDS settings the backend applies, exposed for the vendor baseline of
// `swarm bench latency`. Vendor types: include only from dds/backends/cyclone/ and bench/.
#pragma once

#include <dds/dds.h>

#include <string>

#include "swarm/dds/participant.hpp"

namespace swarm::dds::backend::cyclone_config {

// The domain's XML configuration for the network profile (passed to dds_create_domain).
std::string domain_config(const ParticipantOptions& o);
// DDS Security properties (the built-in plugins) on a participant QoS.
void set_security(dds_qos_t* q, const SecurityFiles& f);
// Writer/reader QoS (including XCDR1 data representation).
void set_qos(dds_qos_t* q, const Qos& s);

}  // namespace swarm::dds::backend::cyclone_config
