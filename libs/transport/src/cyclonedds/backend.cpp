// Cyclone DDS backend: the C API from C++, a loopback-only domain config unless options say otherwise.
#include <arpa/inet.h>
#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "../backends.hpp"
#include "../bounds.hpp"
#include "../security.hpp"
#include "../socket_buffers.hpp"
#include "convert.hpp"

namespace dtrrt::transport::cyclone {
namespace {

using detail::EndpointSpec;

std::string err(const char* what, dds_return_t rc) {
  return std::string(what) + ": " + dds_strretcode(rc);
}

bool isIpv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

std::string domainConfig(const TransportOptions& o) {
  std::string x = "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/>";
  // An opted-in interface outranks loopback: Cyclone 0.10 sends unicast discovery to the peers from its
  // highest-priority interface, and from loopback's socket every such send fails (seen in two network
  // namespaces with multicast off on the link: "ddsi_udp_conn_write ... failed with retcode -3").
  for (const auto& i : o.interfaces) {
    x += (isIpv4(i) ? "<NetworkInterface address=\"" + i : "<NetworkInterface name=\"" + i) +
         "\" priority=\"10\"/>";
  }
  x += "</Interfaces>";
  // A network may drop multicast while its interfaces claim it (Wi-Fi, cloud, a switch without a querier):
  // Cyclone would then send a sample with several readers to a multicast group and lose it. Discovery only.
  if (!o.interfaces.empty()) x += "<AllowMulticast>spdp</AllowMulticast>";
  // Loopback's MTU is 64 KiB: large datagrams instead of Cyclone's default 1344-byte fragments cut the cost
  // of a 1 MB map from hundreds of fragments to a few (and Fast DDS readers reassemble them much faster).
  x += "<MaxMessageSize>65000B</MaxMessageSize><FragmentSize>64000B</FragmentSize></General>";
  if (!o.peers.empty()) {
    x += "<Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</"
         "MaxAutoParticipantIndex>"
         "<Peers>";
    // Without multicast on the link Cyclone turns multicast off altogether, and the participants of this
    // computer would no longer find each other: they are peers too.
    x += "<Peer address=\"127.0.0.1\"/>";
    for (const auto& p : o.peers) x += "<Peer address=\"" + p + "\"/>";
    x += "</Peers></Discovery>";
  }
  // Large samples (maps) arrive in bursts of fragments; a bigger socket buffer avoids loss and repair. With
  // min = max = 4 MiB the 1 MiB p99 fell from 5-6 ms to 3-4 ms (dds_latency_bench). Cyclone refuses to start
  // when it cannot get `min`, so where the kernel caps buffers lower it takes what it gets (and the
  // participant's start-up warning gives the sysctl command).
  // A writer holding more unacknowledged data than the high watermark blocks until acked; the adaptive
  // default starts at 30 KiB, far below one map, so every map would wait for an ACK of the one before.
  x += std::string("<Internal><SocketReceiveBufferSize min=\"") +
       (detail::socketBufferAdvice().empty() ? "4MB" : "default") +
       "\" max=\"4MB\"/>"
       "<Watermarks><WhcHigh>16MB</WhcHigh><WhcHighInit>16MB</WhcHighInit></Watermarks></Internal>";
  // Expert override for tuning or tracing, appended last so that it wins.
  if (const char* extra = std::getenv("DTRRT_CYCLONEDDS_XML")) x += extra;
  return x;
}

// The participant's DDS Security properties: the builtin plugins, which Debian installs in
// /usr/lib/<arch>/libddsc0debian/ and libddsc finds there by name, and the files of --secure DIR. Set on the
// participant rather than in the domain's XML, so that a second participant of the process on the same
// domain may have another identity.
dds_qos_t* securityQos(const TransportOptions& o) {
  const auto f = detail::securityFiles(o);
  dds_qos_t* qos = dds_create_qos();
  auto set = [&](const char* name, const std::string& value) { dds_qset_prop(qos, name, value.c_str()); };
  set("dds.sec.auth.library.path", "dds_security_auth");
  set("dds.sec.auth.library.init", "init_authentication");
  set("dds.sec.auth.library.finalize", "finalize_authentication");
  set("dds.sec.crypto.library.path", "dds_security_crypto");
  set("dds.sec.crypto.library.init", "init_crypto");
  set("dds.sec.crypto.library.finalize", "finalize_crypto");
  set("dds.sec.access.library.path", "dds_security_ac");
  set("dds.sec.access.library.init", "init_access_control");
  set("dds.sec.access.library.finalize", "finalize_access_control");
  set("dds.sec.auth.identity_ca", "file:" + f.identity_ca);
  set("dds.sec.auth.identity_certificate", "file:" + f.certificate);
  set("dds.sec.auth.private_key", "file:" + f.private_key);
  set("dds.sec.access.permissions_ca", "file:" + f.permissions_ca);
  set("dds.sec.access.governance", "file:" + f.governance);
  set("dds.sec.access.permissions", "file:" + f.permissions);
  return qos;
}

dds_qos_t* makeQos(const QosSettings& q, bool writer) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(
      qos, q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
      DDS_SECS(1));
  dds_qset_durability(qos, q.durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                       : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, q.depth);
  if (q.deadline) dds_qset_deadline(qos, q.deadline->count());
  dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC,
                      q.liveliness_lease ? q.liveliness_lease->count() : DDS_INFINITY);
  (void)writer;
  return qos;
}

MatchedStatus matched(int32_t current, int32_t change, uint32_t total) {
  return {current, change, static_cast<int>(total)};
}

WriterId guidOf(dds_entity_t entity) {
  WriterId id;
  dds_guid_t g{};
  if (dds_get_guid(entity, &g) != DDS_RETCODE_OK) return id;
  std::copy(std::begin(g.v), std::end(g.v), id.bytes.begin());
  return id;
}

template <msgs::Message A>
class Writer final : public detail::WriterBase {
 public:
  Writer(std::string topic, WriterEvents events) : topic_(std::move(topic)), events_(std::move(events)) {}
  ~Writer() override {
    if (writer_ > 0) dds_delete(writer_);
  }

  Expected<void> open(dds_entity_t participant, dds_entity_t topic, const QosSettings& q) {
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_publication_matched(l, [](dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
      auto* self = static_cast<Writer*>(arg);
      if (self->events_.on_matched)
        self->events_.on_matched(matched(s.current_count, s.current_count_change, s.total_count));
    });
    dds_lset_offered_deadline_missed(
        l, [](dds_entity_t, const dds_offered_deadline_missed_status_t s, void* arg) {
          auto* self = static_cast<Writer*>(arg);
          if (self->events_.on_deadline_missed)
            self->events_.on_deadline_missed({static_cast<int>(s.total_count), s.total_count_change});
        });
    dds_lset_liveliness_lost(l, [](dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
      auto* self = static_cast<Writer*>(arg);
      if (self->events_.on_liveliness_lost) self->events_.on_liveliness_lost(static_cast<int>(s.total_count));
    });
    dds_lset_offered_incompatible_qos(
        l, [](dds_entity_t, const dds_offered_incompatible_qos_status_t s, void* arg) {
          spdlog::warn("transport: writer on {} found a reader with incompatible QoS (policy id {})",
                       static_cast<Writer*>(arg)->topic_, s.last_policy_id);
        });
    dds_qos_t* qos = makeQos(q, true);
    writer_ = dds_create_writer(participant, topic, qos, l);
    dds_delete_qos(qos);
    dds_delete_listener(l);
    if (writer_ < 0) return Error{err(("creating the writer on " + topic_).c_str(), writer_)};
    return success();
  }

  Expected<void> write(const void* msg) override {
    const auto& app = *static_cast<const A*>(msg);
    if (auto e = detail::checkBounds(app); !e.empty()) return Error{e + "; not published on " + topic_};
    typename CType<A>::type sample{};
    Arena arena;
    toC(app, sample, arena);
    const dds_return_t rc = dds_write(writer_, &sample);
    if (rc != DDS_RETCODE_OK) return Error{err(("write on " + topic_).c_str(), rc)};
    return success();
  }

  int matchedCount() const override {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(writer_, &s) == DDS_RETCODE_OK ? s.current_count : 0;
  }

  // Cyclone DDS's C API writes no related sample identity, so ROS 2 rmw_fastrtps clients cannot tell its
  // replies apart (ROS2-INTERFACES.md, 3.5): services that need one run on the Fast DDS backend.
  Expected<std::int64_t> writeRelated(const void*, const RelatedSample&) override {
    return Error{"the Cyclone DDS backend cannot write a related sample identity (on " + topic_ +
                 "): serve ROS 2 services and actions with --dds fastdds"};
  }
  bool matchedWith(const WriterId&) const override { return false; }
  WriterId guid() const override { return guidOf(writer_); }

 private:
  std::string topic_;
  WriterEvents events_;
  dds_entity_t writer_ = 0;
};

template <msgs::Message A>
class Reader final : public detail::ReaderBase {
 public:
  Reader(std::string topic, detail::SampleCallback cb, ReaderEvents events, detail::SampleFilter filter)
      : topic_(std::move(topic)),
        on_sample_(std::move(cb)),
        events_(std::move(events)),
        filter_(std::move(filter)) {}
  ~Reader() override {
    if (reader_ > 0) dds_delete(reader_);  // waits for a running listener callback
  }

  Expected<void> open(dds_entity_t participant, dds_entity_t topic, const QosSettings& q) {
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, [](dds_entity_t rd, void* arg) { static_cast<Reader*>(arg)->takeAll(rd); });
    dds_lset_subscription_matched(l, [](dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
      auto* self = static_cast<Reader*>(arg);
      if (self->events_.on_matched)
        self->events_.on_matched(matched(s.current_count, s.current_count_change, s.total_count));
    });
    dds_lset_requested_deadline_missed(
        l, [](dds_entity_t, const dds_requested_deadline_missed_status_t s, void* arg) {
          auto* self = static_cast<Reader*>(arg);
          if (self->events_.on_deadline_missed)
            self->events_.on_deadline_missed({static_cast<int>(s.total_count), s.total_count_change});
        });
    dds_lset_liveliness_changed(l, [](dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
      auto* self = static_cast<Reader*>(arg);
      if (!self->events_.on_liveliness_changed) return;
      LivelinessChangedStatus out{static_cast<int>(s.alive_count),
                                  static_cast<int>(s.not_alive_count),
                                  s.alive_count_change,
                                  s.not_alive_count_change,
                                  {}};
      std::memcpy(out.last_writer.bytes.data(), &s.last_publication_handle,
                  sizeof(s.last_publication_handle));
      self->events_.on_liveliness_changed(out);
    });
    dds_lset_requested_incompatible_qos(
        l, [](dds_entity_t, const dds_requested_incompatible_qos_status_t s, void* arg) {
          auto* self = static_cast<Reader*>(arg);
          if (self->events_.on_incompatible_qos)
            return self->events_.on_incompatible_qos(static_cast<int>(s.last_policy_id));
          spdlog::warn("transport: reader on {} found a writer with incompatible QoS (policy id {})",
                       self->topic_, s.last_policy_id);
        });
    dds_qos_t* qos = makeQos(q, false);
    reader_ = dds_create_reader(participant, topic, qos, l);
    dds_delete_qos(qos);
    dds_delete_listener(l);
    if (reader_ < 0) return Error{err(("creating the reader on " + topic_).c_str(), reader_)};
    return success();
  }

  int matchedCount() const override {
    dds_subscription_matched_status_t s{};
    return dds_get_subscription_matched_status(reader_, &s) == DDS_RETCODE_OK ? s.current_count : 0;
  }

  WriterId guid() const override { return guidOf(reader_); }

 private:
  void takeAll(dds_entity_t rd) {
    constexpr int kBatch = 8;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    for (;;) {
      const dds_return_t n = dds_take(rd, samples, infos, kBatch, kBatch);  // loaned samples
      if (n <= 0) return;
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        SampleInfo origin;
        static_assert(sizeof(infos[i].publication_handle) <= sizeof(origin.writer.bytes));
        std::memcpy(origin.writer.bytes.data(), &infos[i].publication_handle,
                    sizeof(infos[i].publication_handle));
        origin.source_timestamp_ns = infos[i].source_timestamp;
        if (filter_ && !filter_(origin)) continue;
        A app;
        fromC(*static_cast<const typename CType<A>::type*>(samples[i]), app);
        try {
          on_sample_(&app, origin);
        } catch (const std::exception& e) {
          spdlog::error("transport: sample callback on {} threw: {}", topic_, e.what());
        }
      }
      dds_return_loan(rd, samples, n);
    }
  }

  std::string topic_;
  detail::SampleCallback on_sample_;
  ReaderEvents events_;
  detail::SampleFilter filter_;
  dds_entity_t reader_ = 0;
};

class CycloneBackend final : public detail::Backend {
 public:
  ~CycloneBackend() override {
    if (participant_ > 0) dds_delete(participant_);
    if (domain_ > 0) dds_delete(domain_);
  }

  Expected<void> open(const TransportOptions& o) {
    const std::string config = domainConfig(o);
    domain_ = dds_create_domain(static_cast<dds_domainid_t>(o.domain), config.c_str());
    // A second participant in this process on the same domain shares the domain (and its config).
    if (domain_ == DDS_RETCODE_PRECONDITION_NOT_MET) domain_ = 0;
    if (domain_ < 0) return Error{err(("creating the domain (config " + config + ")").c_str(), domain_)};
    dds_qos_t* qos = o.secure_dir.empty() ? nullptr : securityQos(o);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(o.domain), qos, nullptr);
    if (qos != nullptr) dds_delete_qos(qos);
    if (participant_ < 0) {
      return Error{err(o.secure_dir.empty() ? "creating the participant"
                                            : "creating the secure participant (see Cyclone's log)",
                       participant_)};
    }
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
    dds_guid_t g{};
    if (dds_get_guid(participant_, &g) != DDS_RETCODE_OK) return "";
    std::string out;
    char buf[3];
    for (auto b : g.v) {
      std::snprintf(buf, sizeof buf, "%02x", b);
      out += buf;
    }
    return out;
  }

 private:
  template <class A>
  Expected<dds_entity_t> topicFor(const std::string& name) {
    std::lock_guard lock(mutex_);
    const dds_entity_t t =
        dds_create_topic(participant_, CType<A>::descriptor(), name.c_str(), nullptr, nullptr);
    if (t < 0) return Error{err(("creating topic " + name).c_str(), t)};
    return t;
  }

  template <class A>
  Expected<std::unique_ptr<detail::WriterBase>> makeWriterT(const EndpointSpec& spec, WriterEvents events) {
    auto topic = topicFor<A>(spec.topic);
    if (!topic) return Error{topic.error()};
    auto w = std::make_unique<Writer<A>>(spec.topic, std::move(events));
    if (auto s = w->open(participant_, topic.value(), spec.qos); !s) return Error{s.error()};
    return std::unique_ptr<detail::WriterBase>(std::move(w));
  }

  template <class A>
  Expected<std::unique_ptr<detail::ReaderBase>> makeReaderT(const EndpointSpec& spec,
                                                            detail::SampleCallback cb, ReaderEvents events,
                                                            detail::SampleFilter filter) {
    auto topic = topicFor<A>(spec.topic);
    if (!topic) return Error{topic.error()};
    auto r = std::make_unique<Reader<A>>(spec.topic, std::move(cb), std::move(events), std::move(filter));
    if (auto s = r->open(participant_, topic.value(), spec.qos); !s) return Error{s.error()};
    return std::unique_ptr<detail::ReaderBase>(std::move(r));
  }

  std::mutex mutex_;
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
};

}  // namespace
}  // namespace dtrrt::transport::cyclone

namespace dtrrt::transport::detail {

Expected<std::shared_ptr<Backend>> makeCycloneDdsBackend(const TransportOptions& options) {
  auto backend = std::make_shared<cyclone::CycloneBackend>();
  if (auto s = backend->open(options); !s) return Error{s.error()};
  return std::shared_ptr<Backend>(std::move(backend));
}

}  // namespace dtrrt::transport::detail
