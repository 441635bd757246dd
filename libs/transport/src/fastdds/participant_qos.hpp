// Fast DDS participant QoS from TransportOptions: loopback-only by default.
#pragma once

#include <chrono>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "dtrrt/transport/options.hpp"

namespace dtrrt::transport::fast {

inline eprosima::fastrtps::Duration_t toDuration(std::chrono::nanoseconds ns) {
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(ns);
  return {static_cast<int32_t>(s.count()), static_cast<uint32_t>((ns - s).count())};
}

Expected<eprosima::fastdds::dds::DomainParticipantQos> participantQos(const TransportOptions& options);

}  // namespace dtrrt::transport::fast
