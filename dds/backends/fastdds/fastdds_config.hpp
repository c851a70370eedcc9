// The Fast DDS settings the backend applies, exposed for the vendor baseline of
// `swarm bench latency` so that it measures Fast DDS under the very same configuration.
// Vendor types: include only from dds/backends/fastdds/ and bench/.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <string>

#include "swarm/dds/participant.hpp"

namespace swarm::dds::backend::fastdds_config {

// Transport and discovery for the network profile; `address` gets the one local address used.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const ParticipantOptions& o, std::string& address);
eprosima::fastdds::dds::DataWriterQos writer_qos(const Qos& q, std::uint32_t max_sample_bytes);
eprosima::fastdds::dds::DataReaderQos reader_qos(const Qos& q, std::uint32_t max_sample_bytes);

}  // namespace swarm::dds::backend::fastdds_config
