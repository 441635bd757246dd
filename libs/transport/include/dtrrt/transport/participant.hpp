// One Participant per process; typed publishers and subscribers on it. The vendor is picked at run time from
// TransportOptions; application code only sees the types in messages.hpp.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <utility>

#include "dtrrt/expected.hpp"
#include "dtrrt/transport/events.hpp"
#include "dtrrt/transport/message_fields.hpp"
#include "dtrrt/transport/options.hpp"
#include "dtrrt/transport/qos.hpp"

namespace dtrrt::transport {

namespace detail {

struct EndpointSpec {
  msgs::MessageType type;
  std::string topic;  // full DDS topic name, rt/...
  QosSettings qos;
};

class WriterBase {
 public:
  virtual ~WriterBase() = default;
  virtual Expected<void> write(const void* msg) = 0;  // msg points at the app type named in the spec
  // Writes with a related sample identity; returns the sequence number the sample was written with.
  virtual Expected<std::int64_t> writeRelated(const void* msg, const RelatedSample& related) = 0;
  virtual int matchedCount() const = 0;
  // Whether the reader of that GUID is matched (a server waits for its reply writer to match the client's
  // reply reader before it replies).
  virtual bool matchedWith(const WriterId& reader) const = 0;
  virtual WriterId guid() const = 0;  // this writer's GUID; empty where the vendor does not say
};

class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  virtual int matchedCount() const = 0;
  virtual WriterId guid() const = 0;  // this reader's GUID; empty where the vendor does not say
};

using SampleCallback = std::function<void(const void* msg, const SampleInfo& info)>;
// Asked before a sample is converted; false drops it (used to deliver once what two readers heard).
using SampleFilter = std::function<bool(const SampleInfo& info)>;

// A vendor backend. Endpoints keep a shared_ptr to it, so it outlives them whatever the destruction order.
class Backend {
 public:
  virtual ~Backend() = default;
  virtual Expected<std::unique_ptr<WriterBase>> makeWriter(const EndpointSpec& spec, WriterEvents events) = 0;
  virtual Expected<std::unique_ptr<ReaderBase>> makeReader(const EndpointSpec& spec, SampleCallback on_sample,
                                                           ReaderEvents events, SampleFilter filter) = 0;
  virtual std::string guid() const = 0;  // 32 hex digits
};

// Durability::kAny: a volatile reader (it matches every writer, and gives the match count and the events)
// plus a transient-local one (it gets the history of transient-local writers). A sample is delivered once,
// and never after a later sample of the same writer.
class EitherDurabilityReader final : public ReaderBase {
 public:
  EitherDurabilityReader(std::unique_ptr<ReaderBase> any_writer, std::unique_ptr<ReaderBase> history)
      : anyWriter_(std::move(any_writer)), history_(std::move(history)) {}
  int matchedCount() const override { return anyWriter_->matchedCount(); }
  WriterId guid() const override { return anyWriter_->guid(); }

 private:
  std::unique_ptr<ReaderBase> anyWriter_;
  std::unique_ptr<ReaderBase> history_;
};

// The filter both readers of an EitherDurabilityReader share.
SampleFilter onceInWriterOrder();

// This participant's entry in the ROS 2 graph: one node (the participant's name, in its namespace) with the
// GUIDs of its readers and writers, published on ros_discovery_info whenever they change, so that
// `ros2 node list` and `ros2 node info` show it (ROS2-INTERFACES.md, 4.2). Endpoints add and remove
// themselves.
class Graph {
 public:
  virtual ~Graph() = default;
  virtual void add(const WriterId& guid, bool reader) = 0;
  virtual void remove(const WriterId& guid, bool reader) = 0;
};

// Polls `done` every `period` until it holds; false after the timeout.
template <class Done>
bool pollUntil(Done done, std::chrono::milliseconds timeout,
               std::chrono::milliseconds period = std::chrono::milliseconds(5)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(period);
  }
  return true;
}

// Polls until `count` remote endpoints are matched; false after the timeout.
template <class Endpoint>
bool waitForMatch(const Endpoint& e, std::chrono::milliseconds timeout, int count) {
  return pollUntil([&] { return e.matchedCount() >= count; }, timeout);
}

}  // namespace detail

template <msgs::Message T>
class Publisher {
 public:
  Publisher(std::shared_ptr<detail::Backend> backend, std::unique_ptr<detail::WriterBase> writer,
            std::string topic, std::shared_ptr<detail::Graph> graph = nullptr)
      : backend_(std::move(backend)),
        writer_(std::move(writer)),
        topic_(std::move(topic)),
        graph_(std::move(graph)) {
    if (graph_) graph_->add(writer_->guid(), false);
  }
  ~Publisher() {
    if (graph_) graph_->remove(writer_->guid(), false);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Refuses (with a message naming the field and its bound) a message that does not fit the IDL bounds.
  Expected<void> publish(const T& msg) { return writer_->write(&msg); }
  // With a related sample identity (requests and replies, as rmw_fastrtps writes them); returns the
  // sample's sequence number. Fails on a vendor that cannot write one (Cyclone DDS's C API).
  Expected<std::int64_t> publishRelated(const T& msg, const RelatedSample& related) {
    return writer_->writeRelated(&msg, related);
  }
  int matchedCount() const { return writer_->matchedCount(); }
  bool matchedWith(const WriterId& reader) const { return writer_->matchedWith(reader); }
  WriterId guid() const { return writer_->guid(); }
  // Matched on this side only: the remote reader may not have matched yet (see DDS-NOTES).
  bool waitForMatch(std::chrono::milliseconds timeout, int count = 1) const {
    return detail::waitForMatch(*this, timeout, count);
  }
  const std::string& topic() const { return topic_; }

 private:
  std::shared_ptr<detail::Backend> backend_;
  std::unique_ptr<detail::WriterBase> writer_;
  std::string topic_;
  std::shared_ptr<detail::Graph> graph_;
};

template <msgs::Message T>
class Subscriber {
 public:
  Subscriber(std::shared_ptr<detail::Backend> backend, std::unique_ptr<detail::ReaderBase> reader,
             std::string topic, std::shared_ptr<detail::Graph> graph = nullptr)
      : backend_(std::move(backend)),
        reader_(std::move(reader)),
        topic_(std::move(topic)),
        graph_(std::move(graph)) {
    if (graph_) graph_->add(reader_->guid(), true);
  }
  ~Subscriber() {
    if (graph_) graph_->remove(reader_->guid(), true);
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  int matchedCount() const { return reader_->matchedCount(); }
  bool waitForMatch(std::chrono::milliseconds timeout, int count = 1) const {
    return detail::waitForMatch(*this, timeout, count);
  }
  const std::string& topic() const { return topic_; }
  WriterId guid() const { return reader_->guid(); }

 private:
  std::shared_ptr<detail::Backend> backend_;
  std::unique_ptr<detail::ReaderBase> reader_;
  std::string topic_;
  std::shared_ptr<detail::Graph> graph_;
};

class Participant {
 public:
  // Fails with a readable message (bad options, DDS refused to start), never crashes.
  static Expected<std::unique_ptr<Participant>> create(const TransportOptions& options);

  const TransportOptions& options() const { return options_; }
  // The participant's GUID, 32 hex digits: which of two participants starts a DDS Security handshake (the
  // smaller GUID) is read from it.
  std::string guid() const { return backend_->guid(); }
  // rt/<namespace>/<name>
  Expected<std::string> topicName(std::string_view name, TopicKind kind = TopicKind::kTopic) const {
    return transport::topicName(options_.ns, name, kind);
  }

  template <msgs::Message T>
  Expected<std::unique_ptr<Publisher<T>>> createPublisher(std::string_view name, const QosSettings& qos,
                                                          WriterEvents events = {}) {
    return createPublisher<T>(TopicKind::kTopic, name, qos, std::move(events));
  }
  // A service's request or reply writer, or a verbatim name (TopicKind).
  template <msgs::Message T>
  Expected<std::unique_ptr<Publisher<T>>> createPublisher(TopicKind kind, std::string_view name,
                                                          const QosSettings& qos, WriterEvents events = {}) {
    auto spec = makeSpec(msgs::MessageTraits<T>::kType, name, kind, qos);
    if (!spec) return Error{spec.error()};
    if (qos.durability == Durability::kAny)
      return Error{"durability 'any' is for readers; a writer on " + spec.value().topic + " must choose"};
    auto writer = backend_->makeWriter(spec.value(), std::move(events));
    if (!writer) return Error{writer.error()};
    return std::make_unique<Publisher<T>>(backend_, std::move(writer.value()), spec.value().topic, graph_);
  }
  template <msgs::Message T>
  Expected<std::unique_ptr<Publisher<T>>> createPublisher(std::string_view name, QosProfile profile,
                                                          WriterEvents events = {}) {
    return createPublisher<T>(name, qos(profile), std::move(events));
  }

  // on_sample runs on a DDS thread, once per received sample; `info` says which writer sent it.
  template <msgs::Message T>
  Expected<std::unique_ptr<Subscriber<T>>> createSubscriber(
      std::string_view name, const QosSettings& qos,
      std::function<void(const T&, const SampleInfo&)> on_sample, ReaderEvents events = {}) {
    return createSubscriber<T>(TopicKind::kTopic, name, qos, std::move(on_sample), std::move(events));
  }
  // A service's request or reply reader, or a verbatim name (TopicKind).
  template <msgs::Message T>
  Expected<std::unique_ptr<Subscriber<T>>> createSubscriber(
      TopicKind kind, std::string_view name, const QosSettings& qos,
      std::function<void(const T&, const SampleInfo&)> on_sample, ReaderEvents events = {}) {
    auto spec = makeSpec(msgs::MessageTraits<T>::kType, name, kind, qos);
    if (!spec) return Error{spec.error()};
    detail::SampleCallback erased = [cb = std::move(on_sample)](const void* msg, const SampleInfo& info) {
      if (cb) cb(*static_cast<const T*>(msg), info);
    };
    auto reader = makeReader(spec.value(), std::move(erased), std::move(events));
    if (!reader) return Error{reader.error()};
    return std::make_unique<Subscriber<T>>(backend_, std::move(reader.value()), spec.value().topic, graph_);
  }
  template <msgs::Message T>
  Expected<std::unique_ptr<Subscriber<T>>> createSubscriber(std::string_view name, const QosSettings& qos,
                                                            std::function<void(const T&)> on_sample,
                                                            ReaderEvents events = {}) {
    return createSubscriber<T>(name, qos,
                               std::function<void(const T&, const SampleInfo&)>(
                                   [cb = std::move(on_sample)](const T& msg, const SampleInfo&) {
                                     if (cb) cb(msg);
                                   }),
                               std::move(events));
  }
  // A profile gives the reader side of it: readerQos(profile).
  template <msgs::Message T>
  Expected<std::unique_ptr<Subscriber<T>>> createSubscriber(std::string_view name, QosProfile profile,
                                                            std::function<void(const T&)> on_sample,
                                                            ReaderEvents events = {}) {
    return createSubscriber<T>(name, readerQos(profile), std::move(on_sample), std::move(events));
  }
  template <msgs::Message T>
  Expected<std::unique_ptr<Subscriber<T>>> createSubscriber(
      std::string_view name, QosProfile profile, std::function<void(const T&, const SampleInfo&)> on_sample,
      ReaderEvents events = {}) {
    return createSubscriber<T>(name, readerQos(profile), std::move(on_sample), std::move(events));
  }

 private:
  Participant(TransportOptions options, std::shared_ptr<detail::Backend> backend,
              std::shared_ptr<detail::Graph> graph)
      : options_(std::move(options)), backend_(std::move(backend)), graph_(std::move(graph)) {}
  Expected<detail::EndpointSpec> makeSpec(msgs::MessageType type, std::string_view name, TopicKind kind,
                                          const QosSettings& qos) const;
  Expected<std::unique_ptr<detail::ReaderBase>> makeReader(const detail::EndpointSpec& spec,
                                                           detail::SampleCallback on_sample,
                                                           ReaderEvents events);

  TransportOptions options_;
  std::shared_ptr<detail::Backend> backend_;
  std::shared_ptr<detail::Graph> graph_;  // null when the node is left out of the ROS 2 graph
};

}  // namespace dtrrt::transport
