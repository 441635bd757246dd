// ROS 2 services over plain DDS, matched request to reply as rmw_fastrtps (ROS 2's default RMW) does it, so
// that rclcpp and rclpy clients and servers on rmw_fastrtps_cpp talk to these (ROS2-INTERFACES.md, 3.5):
// - a request carries a related sample identity naming the client's reply reader;
// - the reply carries that GUID with the request's sequence number, and goes out only once the reply writer
//   has matched that reader;
// - every client hears every reply and keeps those that name it.
// Needs the Fast DDS backend: Cyclone DDS's C API can neither write nor read a related sample identity.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <utility>

#include "dtrrt/expected.hpp"
#include "dtrrt/transport/participant.hpp"

namespace dtrrt::transport {

// Which request a reply answers: the client's reply reader (or, from a client that names none, its request
// writer) and the request's sequence number.
struct RequestId {
  WriterId client;
  std::int64_t sequence = -1;
  bool operator==(const RequestId&) const = default;
};

// Reliable, volatile, keep-last 10: rmw_qos_profile_services_default.
inline QosSettings serviceQos() {
  return qos(QosProfile::kCommand);
}

namespace detail {
// In an RTPS entityId the last byte is the kind: 0x04 and 0x07 are readers (with and without a key).
inline bool isReaderGuid(const WriterId& id) {
  const std::uint8_t kind = id.bytes[15];
  return kind == 0x04 || kind == 0x07;
}
}  // namespace detail

template <msgs::Message Req, msgs::Message Rep>
class ServiceServer {
 public:
  // Every reply goes to every client's reader, so a burst to several clients overran a writer history of 10
  // (ROS 2's service depth) before the slowest reader had acknowledged: replies were lost. History depth is
  // not part of QoS matching, so a deeper one still matches every ROS 2 client.
  static constexpr int kReplyHistory = 100;

  // Runs on a DDS thread: queue the request and reply from the application's own thread (a reply can wait
  // for its match).
  using OnRequest = std::function<void(const Req&, const RequestId&)>;

  // `name` is the service's name under the namespace ("navigate_to_pose/_action/send_goal").
  static Expected<std::unique_ptr<ServiceServer>> create(Participant& p, std::string_view name,
                                                         OnRequest on_request) {
    if (p.options().vendor != Vendor::kFastDds) {
      return Error{"service " + std::string(name) +
                   ": ROS 2 services and actions are served on the Fast DDS backend only (--dds fastdds): "
                   "Cyclone DDS's C API carries no related sample identity"};
    }
    std::unique_ptr<ServiceServer> s(new ServiceServer());
    auto replyQos = serviceQos();
    replyQos.depth = kReplyHistory;
    auto replies = p.createPublisher<Rep>(TopicKind::kReply, name, replyQos);
    if (!replies) return Error{replies.error()};
    s->replies_ = std::move(replies.value());
    auto requests = p.createSubscriber<Req>(
        TopicKind::kRequest, name, serviceQos(),
        std::function<void(const Req&, const SampleInfo&)>(
            [cb = std::move(on_request)](const Req& req, const SampleInfo& info) {
              // rmw_fastrtps: the related GUID when the client named one, else the request writer.
              RequestId id{info.related_guid.empty() ? info.writer : info.related_guid,
                           static_cast<std::int64_t>(info.sequence)};
              if (cb) cb(req, id);
            }));
    if (!requests) return Error{requests.error()};
    s->requests_ = std::move(requests.value());
    return s;
  }

  // Waits up to `match_wait` for the reply writer to match the client's reply reader (a client's reader and
  // writer are discovered one by one), then replies. A client that is gone is an error naming it.
  Expected<void> reply(const RequestId& id, const Rep& rep,
                       std::chrono::milliseconds match_wait = std::chrono::milliseconds(100)) {
    if (detail::isReaderGuid(id.client) &&
        !detail::pollUntil([&] { return replies_->matchedWith(id.client); }, match_wait,
                           std::chrono::milliseconds(2))) {
      return Error{"the client's reply reader " + id.client.str() + " is not matched on " +
                   replies_->topic() + ": reply dropped"};
    }
    auto seq = replies_->publishRelated(rep, RelatedSample{id.client, id.sequence});
    if (!seq) return Error{seq.error()};
    return success();
  }

  int clientsMatched() const { return requests_->matchedCount(); }
  const std::string& requestTopic() const { return requests_->topic(); }
  WriterId requestReaderGuid() const { return requests_->guid(); }
  WriterId replyWriterGuid() const { return replies_->guid(); }

 private:
  ServiceServer() = default;
  std::unique_ptr<Publisher<Rep>> replies_;
  std::unique_ptr<Subscriber<Req>> requests_;
};

template <msgs::Message Req, msgs::Message Rep>
class ServiceClient {
 public:
  // Runs on a DDS thread, once per reply to one of this client's requests (by its sequence number).
  using OnReply = std::function<void(const Rep&, std::int64_t sequence)>;

  static Expected<std::unique_ptr<ServiceClient>> create(Participant& p, std::string_view name,
                                                         OnReply on_reply) {
    if (p.options().vendor != Vendor::kFastDds) {
      return Error{"service " + std::string(name) +
                   ": ROS 2 service clients run on the Fast DDS backend only (--dds fastdds)"};
    }
    std::unique_ptr<ServiceClient> c(new ServiceClient());
    auto requests = p.createPublisher<Req>(TopicKind::kRequest, name, serviceQos());
    if (!requests) return Error{requests.error()};
    c->requests_ = std::move(requests.value());
    c->writerGuid_ = c->requests_->guid();
    ServiceClient* self = c.get();
    // Deeper than ROS 2's 10, for the same reason as the server's writer: this reader hears every client's
    // replies, and a slow callback must not lose this client's own.
    auto replyQos = serviceQos();
    replyQos.depth = ServiceServer<Req, Rep>::kReplyHistory;
    auto replies = p.createSubscriber<Rep>(
        TopicKind::kReply, name, replyQos,
        std::function<void(const Rep&, const SampleInfo&)>(
            [self, cb = std::move(on_reply)](const Rep& rep, const SampleInfo& info) {
              if (!self->ready_.load()) return;
              // Every client's reader hears every reply: keep those that name this client.
              if (info.related_guid != self->readerGuid_ && info.related_guid != self->writerGuid_) return;
              if (cb) cb(rep, info.related_sequence);
            }));
    if (!replies) return Error{replies.error()};
    c->replies_ = std::move(replies.value());
    c->readerGuid_ = c->replies_->guid();
    c->ready_.store(true);
    return c;
  }

  // Sends a request; returns its sequence number, which its reply carries.
  Expected<std::int64_t> call(const Req& req) {
    return requests_->publishRelated(req, RelatedSample{readerGuid_, -1});
  }

  // A server is there: the request writer and the reply reader are both matched (rclcpp's
  // service_is_ready). The server's side may match a moment later; a reply waits for it.
  bool serverReady() const { return requests_->matchedCount() > 0 && replies_->matchedCount() > 0; }
  bool waitForServer(std::chrono::milliseconds timeout) const {
    return detail::pollUntil([this] { return serverReady(); }, timeout);
  }
  WriterId replyReaderGuid() const { return readerGuid_; }
  WriterId requestWriterGuid() const { return writerGuid_; }

 private:
  ServiceClient() = default;
  std::unique_ptr<Publisher<Req>> requests_;
  std::unique_ptr<Subscriber<Rep>> replies_;
  WriterId writerGuid_;
  WriterId readerGuid_;
  std::atomic<bool> ready_{false};
};

}  // namespace dtrrt::transport
