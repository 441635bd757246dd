#include "dtrrt/transport/participant.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <vector>

#include "backends.hpp"
#include "ros_graph.hpp"
#include "socket_buffers.hpp"

namespace dtrrt::transport {

Expected<std::unique_ptr<Participant>> Participant::create(const TransportOptions& requested) {
  if (auto s = validate(requested); !s) return Error{"transport options: " + s.error()};
  TransportOptions options = requested;
  for (const auto& i : options.interfaces) {
    if (auto up = waitInterfaceRunning(i, options.interface_wait_s); !up) {
      return Error{"transport options: --dds-interface: " + up.error()};
    }
  }
  std::vector<std::string> left_out;
  auto peers = resolvePeers(
      options.peers, [&](const std::string& peer) { return resolvePeer(peer, options.peer_resolve_wait_s); },
      &left_out);
  if (!peers) return Error{"transport options: --dds-peer: " + peers.error()};
  for (const auto& why : left_out) {
    spdlog::warn("{}: started without it (it finds this node if it lists this node as a peer)", why);
  }
  options.peers = std::move(peers.value());
  detail::warnAboutSocketBuffersOnce();
  auto backend = options.vendor == Vendor::kFastDds ? detail::makeFastDdsBackend(options)
                                                    : detail::makeCycloneDdsBackend(options);
  if (!backend) return Error{std::string(toString(options.vendor)) + ": " + backend.error()};
  spdlog::debug("transport: {} participant on domain {}, namespace '{}', {}", toString(options.vendor),
                options.domain, options.ns,
                options.interfaces.empty() ? "loopback only" : "extra interfaces");
  auto graph = detail::makeRosGraph(backend.value(), options);
  return std::unique_ptr<Participant>(new Participant(options, std::move(backend.value()), std::move(graph)));
}

Expected<detail::EndpointSpec> Participant::makeSpec(msgs::MessageType type, std::string_view name,
                                                     TopicKind kind, const QosSettings& q) const {
  auto topic = topicName(name, kind);
  if (!topic) return Error{topic.error()};
  if (q.depth < 1) return Error{"QoS depth must be at least 1 on " + topic.value()};
  if (q.deadline && q.deadline->count() <= 0)
    return Error{"QoS deadline must be positive on " + topic.value()};
  if (q.liveliness_lease && q.liveliness_lease->count() <= 0)
    return Error{"QoS liveliness lease must be positive on " + topic.value()};
  return detail::EndpointSpec{type, std::move(topic.value()), q};
}

Expected<std::unique_ptr<detail::ReaderBase>> Participant::makeReader(const detail::EndpointSpec& spec,
                                                                      detail::SampleCallback on_sample,
                                                                      ReaderEvents events) {
  if (spec.qos.durability != Durability::kAny) return backend_->makeReader(spec, on_sample, events, {});
  const detail::SampleFilter once = detail::onceInWriterOrder();
  detail::EndpointSpec volatileSpec = spec;
  volatileSpec.qos.durability = Durability::kVolatile;
  auto anyWriter = backend_->makeReader(volatileSpec, on_sample, std::move(events), once);
  if (!anyWriter) return Error{anyWriter.error()};
  detail::EndpointSpec historySpec = spec;
  historySpec.qos.durability = Durability::kTransientLocal;
  // A volatile writer (rviz2's goal tool, a ROS 2 driver) is the other half's: that mismatch is expected.
  ReaderEvents historyEvents;
  historyEvents.on_incompatible_qos = [topic = spec.topic](int policy) {
    constexpr int kDurability = 2;  // DURABILITY_QOS_POLICY_ID, the same on both vendors
    if (policy != kDurability) {
      spdlog::warn("transport: reader on {} found a writer with incompatible QoS (policy id {})", topic,
                   policy);
    }
  };
  auto history = backend_->makeReader(historySpec, std::move(on_sample), historyEvents, once);
  if (!history) return Error{history.error()};
  return std::unique_ptr<detail::ReaderBase>(
      new detail::EitherDurabilityReader(std::move(anyWriter.value()), std::move(history.value())));
}

namespace detail {

SampleFilter onceInWriterOrder() {
  struct Seen {
    std::mutex mutex;
    std::map<WriterId, std::pair<std::uint64_t, std::int64_t>> last;  // sequence, source time
  };
  auto seen = std::make_shared<Seen>();
  return [seen](const SampleInfo& info) {
    std::lock_guard lock(seen->mutex);
    auto [it, first] = seen->last.try_emplace(info.writer, info.sequence, info.source_timestamp_ns);
    if (first) return true;
    auto& [sequence, stamp] = it->second;
    // The sequence number orders a writer's samples where the vendor gives it; else its source time does.
    const bool later = info.sequence != 0 ? info.sequence > sequence : info.source_timestamp_ns > stamp;
    if (!later) return false;
    sequence = info.sequence;
    stamp = info.source_timestamp_ns;
    return true;
  };
}

}  // namespace detail

std::string WriterId::str() const {
  std::string out;
  char buf[3];
  for (std::uint8_t b : bytes) {
    std::snprintf(buf, sizeof buf, "%02x", b);
    out += buf;
  }
  return out;
}

}  // namespace dtrrt::transport
