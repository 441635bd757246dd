// Fast DDS backend: UDPv4 on loopback only (plus opted-in interfaces), optional shared memory, short
// heartbeat.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>

#include "../backends.hpp"
#include "../bounds.hpp"
#include "convert.hpp"
#include "participant_qos.hpp"

namespace dtrrt::transport::fast {
namespace {

namespace fdds = eprosima::fastdds::dds;
using detail::EndpointSpec;
using RC = eprosima::fastrtps::types::ReturnCode_t;

MatchedStatus matched(int32_t current, int32_t change, int32_t total) {
  return {current, change, total};
}

// A GUID as 16 bytes in wire order: guidPrefix then entityId (an InstanceHandle_t holds the same bytes).
WriterId idOf(const eprosima::fastrtps::rtps::GUID_t& g) {
  WriterId id;
  std::copy(std::begin(g.guidPrefix.value), std::end(g.guidPrefix.value), id.bytes.begin());
  std::copy(std::begin(g.entityId.value), std::end(g.entityId.value), id.bytes.begin() + 12);
  return id;
}

WriterId idOf(const fdds::InstanceHandle_t& h) {
  WriterId id;
  for (std::size_t k = 0; k < id.bytes.size(); ++k) id.bytes[k] = h.value[k];
  return id;
}

eprosima::fastrtps::rtps::GUID_t guidOf(const WriterId& id) {
  eprosima::fastrtps::rtps::GUID_t g;
  std::copy(id.bytes.begin(), id.bytes.begin() + 12, std::begin(g.guidPrefix.value));
  std::copy(id.bytes.begin() + 12, id.bytes.end(), std::begin(g.entityId.value));
  return g;
}

eprosima::fastrtps::rtps::SequenceNumber_t sequenceOf(std::int64_t n) {
  if (n < 0) return eprosima::fastrtps::rtps::SequenceNumber_t::unknown();
  return {static_cast<int32_t>(n >> 32), static_cast<uint32_t>(n & 0xffffffffU)};
}

template <class Q>
void applyCommon(Q& q, const QosSettings& s) {
  q.reliability().kind = s.reliability == Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                 : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = s.durability == Durability::kTransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                    : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = s.depth;
  q.resource_limits().max_samples_per_instance = s.depth;
  // One more than the depth: a reliable keep-last-1 reader with room for exactly one sample never received
  // a volatile writer's samples here (Fast DDS 2.9.1; a Cyclone reader of the same writer did).
  q.resource_limits().max_samples = s.depth + 1;
  q.resource_limits().allocated_samples = s.depth;
  if (s.deadline) q.deadline().period = toDuration(*s.deadline);
  q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration =
      s.liveliness_lease ? toDuration(*s.liveliness_lease) : eprosima::fastrtps::c_TimeInfinite;
  // Payloads are allocated at their real size: a 16 Mi-cell bound must not be preallocated per sample.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  q.data_sharing().off();
}

template <msgs::Message A>
class Writer final : public detail::WriterBase, public fdds::DataWriterListener {
 public:
  Writer(std::string topic, WriterEvents events) : topic_(std::move(topic)), events_(std::move(events)) {}
  ~Writer() override {
    if (writer_ != nullptr) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
    }
  }

  Expected<void> open(fdds::Publisher* publisher, fdds::Topic* topic, const QosSettings& s) {
    publisher_ = publisher;
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    applyCommon(q, s);
    if (s.liveliness_lease) q.liveliness().announcement_period = toDuration(*s.liveliness_lease / 3);
    // The default 3 s heartbeat makes late joiners and loss repair wait up to 3 s.
    q.reliable_writer_qos().times.heartbeatPeriod = toDuration(std::chrono::milliseconds(100));
    q.reliable_writer_qos().times.nackResponseDelay = toDuration(std::chrono::milliseconds(1));
    // Without it every send wakes the event thread, which then fights the next write for the writer's lock:
    // 1 KiB p50 went from 46 to 27 us with it (dds_latency_bench). A NACK within 10 ms of a send is ignored;
    // the reader repeats it after the next heartbeat (100 ms).
    q.reliable_writer_qos().times.nackSupressionDuration = toDuration(std::chrono::milliseconds(10));
    writer_ = publisher->create_datawriter(topic, q, this, fdds::StatusMask::all());
    if (writer_ == nullptr) return Error{"creating the writer on " + topic_ + " failed (see Fast DDS log)"};
    return success();
  }

  Expected<void> write(const void* msg) override {
    const auto& app = *static_cast<const A*>(msg);
    if (auto e = detail::checkBounds(app); !e.empty()) return Error{e + "; not published on " + topic_};
    typename FType<A>::type sample;
    toF(app, sample);
    try {
      const RC rc = writer_->write(&sample, fdds::HANDLE_NIL);
      if (rc != RC::RETCODE_OK)
        return Error{"write on " + topic_ + " failed, Fast DDS code " + std::to_string(rc())};
    } catch (const std::exception& e) {
      return Error{"write on " + topic_ + " failed: " + e.what()};
    }
    return success();
  }

  Expected<std::int64_t> writeRelated(const void* msg, const RelatedSample& related) override {
    const auto& app = *static_cast<const A*>(msg);
    if (auto e = detail::checkBounds(app); !e.empty()) return Error{e + "; not published on " + topic_};
    typename FType<A>::type sample;
    toF(app, sample);
    eprosima::fastrtps::rtps::WriteParams params;
    params.related_sample_identity().writer_guid(guidOf(related.guid));
    params.related_sample_identity().sequence_number(sequenceOf(related.sequence));
    try {
      if (!writer_->write(&sample, params)) return Error{"write on " + topic_ + " failed (see Fast DDS log)"};
    } catch (const std::exception& e) {
      return Error{"write on " + topic_ + " failed: " + e.what()};
    }
    return params.sample_identity().sequence_number().to64long();
  }

  int matchedCount() const override {
    fdds::PublicationMatchedStatus st;
    return writer_->get_publication_matched_status(st) == RC::RETCODE_OK ? st.current_count : 0;
  }

  bool matchedWith(const WriterId& reader) const override {
    std::lock_guard lock(matchedMutex_);
    return matchedReaders_.count(reader) > 0;
  }

  WriterId guid() const override { return idOf(writer_->guid()); }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    {
      // DataWriter::get_matched_subscriptions is unsupported in 2.9.1: the matched readers are tracked here,
      // as rmw_fastrtps does for its reply writers.
      std::lock_guard lock(matchedMutex_);
      if (s.current_count_change > 0) matchedReaders_.insert(idOf(s.last_subscription_handle));
      if (s.current_count_change < 0) matchedReaders_.erase(idOf(s.last_subscription_handle));
    }
    if (events_.on_matched)
      events_.on_matched(matched(s.current_count, s.current_count_change, s.total_count));
  }
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) override {
    if (events_.on_deadline_missed)
      events_.on_deadline_missed({static_cast<int>(s.total_count), static_cast<int>(s.total_count_change)});
  }
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) override {
    if (events_.on_liveliness_lost) events_.on_liveliness_lost(s.total_count);
  }
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override {
    spdlog::warn("transport: writer on {} found a reader with incompatible QoS (policy id {})", topic_,
                 s.last_policy_id);
  }

 private:
  std::string topic_;
  WriterEvents events_;
  fdds::Publisher* publisher_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  mutable std::mutex matchedMutex_;
  std::set<WriterId> matchedReaders_;
};

template <msgs::Message A>
class Reader final : public detail::ReaderBase, public fdds::DataReaderListener {
 public:
  Reader(std::string topic, detail::SampleCallback cb, ReaderEvents events, detail::SampleFilter filter)
      : topic_(std::move(topic)),
        on_sample_(std::move(cb)),
        events_(std::move(events)),
        filter_(std::move(filter)) {}
  ~Reader() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
  }

  Expected<void> open(fdds::Subscriber* subscriber, fdds::Topic* topic, const QosSettings& s) {
    subscriber_ = subscriber;
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    applyCommon(q, s);
    q.reliable_reader_qos().times.heartbeatResponseDelay = toDuration(std::chrono::milliseconds(1));
    reader_ = subscriber->create_datareader(topic, q, this, fdds::StatusMask::all());
    if (reader_ == nullptr) return Error{"creating the reader on " + topic_ + " failed (see Fast DDS log)"};
    return success();
  }

  int matchedCount() const override {
    fdds::SubscriptionMatchedStatus st;
    return reader_->get_subscription_matched_status(st) == RC::RETCODE_OK ? st.current_count : 0;
  }

  WriterId guid() const override { return idOf(reader_->guid()); }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == RC::RETCODE_OK) {
      if (!info.valid_data) continue;
      const SampleInfo origin = originOf(info);
      if (filter_ && !filter_(origin)) continue;
      A app;
      moveF(sample_, app);
      try {
        on_sample_(&app, origin);
      } catch (const std::exception& e) {
        spdlog::error("transport: sample callback on {} threw: {}", topic_, e.what());
      }
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    if (events_.on_matched)
      events_.on_matched(matched(s.current_count, s.current_count_change, s.total_count));
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& s) override {
    if (events_.on_deadline_missed)
      events_.on_deadline_missed({static_cast<int>(s.total_count), static_cast<int>(s.total_count_change)});
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    if (!events_.on_liveliness_changed) return;
    events_.on_liveliness_changed({s.alive_count, s.not_alive_count, s.alive_count_change,
                                   s.not_alive_count_change, idOf(s.last_publication_handle)});
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& s) override {
    if (events_.on_incompatible_qos) return events_.on_incompatible_qos(static_cast<int>(s.last_policy_id));
    spdlog::warn("transport: reader on {} found a writer with incompatible QoS (policy id {})", topic_,
                 s.last_policy_id);
  }

 private:
  static SampleInfo originOf(const fdds::SampleInfo& info) {
    SampleInfo o;
    o.writer = idOf(info.publication_handle);
    o.source_timestamp_ns = static_cast<std::int64_t>(info.source_timestamp.to_ns());
    o.sequence = info.sample_identity.sequence_number().to64long();
    if (info.related_sample_identity.writer_guid() != eprosima::fastrtps::rtps::GUID_t::unknown()) {
      o.related_guid = idOf(info.related_sample_identity.writer_guid());
      const auto& seq = info.related_sample_identity.sequence_number();
      if (seq != eprosima::fastrtps::rtps::SequenceNumber_t::unknown()) o.related_sequence = seq.to64long();
    }
    return o;
  }

  std::string topic_;
  detail::SampleCallback on_sample_;
  ReaderEvents events_;
  detail::SampleFilter filter_;
  typename FType<A>::type sample_;  // reused: only the listener thread of this reader touches it
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

class FastBackend final : public detail::Backend {
 public:
  ~FastBackend() override {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  Expected<void> open(const TransportOptions& o) {
    auto pq = participantQos(o);
    if (!pq) return Error{pq.error()};
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(o.domain, pq.value());
    if (participant_ == nullptr) return Error{"creating the participant failed (see Fast DDS log)"};
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr)
      return Error{"creating the publisher/subscriber failed"};
    return success();
  }

  Expected<std::unique_ptr<detail::WriterBase>> makeWriter(const EndpointSpec& spec,
                                                           WriterEvents events) override {
    switch (spec.type) {
#define DTRRT_CASE_(pkg, T)          \
  case msgs::MessageType::pkg##_##T: \
    return makeWriterT<msgs::pkg::T>(spec, std::move(events));
      DTRRT_MESSAGE_TYPES(DTRRT_CASE_)
#undef DTRRT_CASE_
    }
    return Error{"unknown message type"};
  }

  Expected<std::unique_ptr<detail::ReaderBase>> makeReader(const EndpointSpec& spec,
                                                           detail::SampleCallback cb, ReaderEvents events,
                                                           detail::SampleFilter filter) override {
    switch (spec.type) {
#define DTRRT_CASE_(pkg, T)          \
  case msgs::MessageType::pkg##_##T: \
    return makeReaderT<msgs::pkg::T>(spec, std::move(cb), std::move(events), std::move(filter));
      DTRRT_MESSAGE_TYPES(DTRRT_CASE_)
#undef DTRRT_CASE_
    }
    return Error{"unknown message type"};
  }

  std::string guid() const override {
    const auto g = participant_->guid();
    std::string out;
    char buf[3];
    for (auto b : g.guidPrefix.value) {
      std::snprintf(buf, sizeof buf, "%02x", b);
      out += buf;
    }
    for (auto b : g.entityId.value) {
      std::snprintf(buf, sizeof buf, "%02x", b);
      out += buf;
    }
    return out;
  }

 private:
  // Registers the type once and creates each topic once (Fast DDS refuses a second topic of the same name).
  template <class A>
  Expected<fdds::Topic*> topicFor(const std::string& name) {
    std::lock_guard lock(mutex_);
    const std::string type_name(msgs::MessageTraits<A>::kDdsTypeName);
    if (!registered_.count(type_name)) {
      fdds::TypeSupport ts(new typename FType<A>::pubsub());
      ts->setName(type_name.c_str());  // before register_type, or the name on the wire is wrong
      if (ts.register_type(participant_) != RC::RETCODE_OK)
        return Error{"registering type " + type_name + " failed"};
      registered_.insert(type_name);
    }
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) return Error{"creating topic " + name + " of type " + type_name + " failed"};
    topics_[name] = t;
    return t;
  }

  template <class A>
  Expected<std::unique_ptr<detail::WriterBase>> makeWriterT(const EndpointSpec& spec, WriterEvents events) {
    auto topic = topicFor<A>(spec.topic);
    if (!topic) return Error{topic.error()};
    auto w = std::make_unique<Writer<A>>(spec.topic, std::move(events));
    if (auto s = w->open(publisher_, topic.value(), spec.qos); !s) return Error{s.error()};
    return std::unique_ptr<detail::WriterBase>(std::move(w));
  }

  template <class A>
  Expected<std::unique_ptr<detail::ReaderBase>> makeReaderT(const EndpointSpec& spec,
                                                            detail::SampleCallback cb, ReaderEvents events,
                                                            detail::SampleFilter filter) {
    auto topic = topicFor<A>(spec.topic);
    if (!topic) return Error{topic.error()};
    auto r = std::make_unique<Reader<A>>(spec.topic, std::move(cb), std::move(events), std::move(filter));
    if (auto s = r->open(subscriber_, topic.value(), spec.qos); !s) return Error{s.error()};
    return std::unique_ptr<detail::ReaderBase>(std::move(r));
  }

  std::mutex mutex_;
  std::set<std::string> registered_;
  std::map<std::string, fdds::Topic*> topics_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

}  // namespace
}  // namespace dtrrt::transport::fast

namespace dtrrt::transport::detail {

Expected<std::shared_ptr<Backend>> makeFastDdsBackend(const TransportOptions& options) {
  auto backend = std::make_shared<fast::FastBackend>();
  if (auto s = backend->open(options); !s) return Error{s.error()};
  return std::shared_ptr<Backend>(std::move(backend));
}

}  // namespace dtrrt::transport::detail
