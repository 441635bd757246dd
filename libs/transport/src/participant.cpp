#include "dtrrt/transport/participant.hpp"

#include <spdlog/spdlog.h>

#include "backends.hpp"

namespace dtrrt::transport {

Result<std::unique_ptr<Participant>> Participant::create(const TransportOptions& options) {
  if (auto s = validate(options); !s) return Error{"transport options: " + s.message()};
  auto backend = options.vendor == Vendor::kFastDds ? detail::makeFastDdsBackend(options)
                                                    : detail::makeCycloneDdsBackend(options);
  if (!backend) return Error{std::string(toString(options.vendor)) + ": " + backend.message()};
  spdlog::debug("transport: {} participant on domain {}, namespace '{}', {}", toString(options.vendor),
                options.domain, options.ns,
                options.interfaces.empty() ? "loopback only" : "extra interfaces");
  return std::unique_ptr<Participant>(new Participant(options, std::move(backend.value())));
}

Result<detail::EndpointSpec> Participant::makeSpec(msgs::MessageType type, std::string_view name,
                                                   const QosSettings& q) const {
  auto topic = topicName(name);
  if (!topic) return Error{topic.message()};
  if (q.depth < 1) return Error{"QoS depth must be at least 1 on " + topic.value()};
  if (q.deadline && q.deadline->count() <= 0)
    return Error{"QoS deadline must be positive on " + topic.value()};
  if (q.liveliness_lease.count() <= 0)
    return Error{"QoS liveliness lease must be positive on " + topic.value()};
  return detail::EndpointSpec{type, std::move(topic.value()), q};
}

}  // namespace dtrrt::transport
