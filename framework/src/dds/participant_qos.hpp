// The loopback-only participant QoS (Fast DDS types: include only where needed).
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

#include "dds/participant.hpp"

namespace canopy::detail {

eprosima::fastdds::dds::DomainParticipantQos localhost_participant_qos(const std::string& name,
                                                                       LoopbackTransports transports);

}  // namespace canopy::detail
