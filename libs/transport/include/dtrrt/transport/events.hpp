// DDS status events handed to the application. Callbacks run on a DDS thread: keep them short, do not block,
// and do not destroy the endpoint from inside its own callback.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

namespace dtrrt::transport {

// Which remote writer a sample came from, unique within this participant (Fast DDS: the writer's GUID;
// Cyclone: its publication handle). Lets a reader bind to one writer and refuse the others.
struct WriterId {
  std::array<std::uint8_t, 16> bytes{};
  bool operator==(const WriterId&) const = default;
  bool operator<(const WriterId& o) const { return bytes < o.bytes; }
  bool empty() const { return *this == WriterId{}; }
  std::string str() const;  // hex, for logs
};

// Where and when a received sample was written.
struct SampleInfo {
  WriterId writer;
  std::int64_t source_timestamp_ns = 0;  // the writer's clock
  std::uint64_t sequence = 0;            // the writer's sequence number; 0 where the vendor does not say
  // The related sample identity (RTPS inline QoS), which ROS 2's rmw_fastrtps uses to match requests and
  // replies: on a request, the GUID of the client's reply reader; on a reply, the request writer's GUID (or
  // the client's reply reader) and the request's sequence number. Empty where the vendor does not carry it.
  WriterId related_guid;
  std::int64_t related_sequence = -1;
};

// What a writer puts in a sample's related sample identity (see SampleInfo). A sequence of -1 is RTPS's
// "unknown" (a request names only its reply reader).
struct RelatedSample {
  WriterId guid;
  std::int64_t sequence = -1;
};

struct MatchedStatus {
  int current_count = 0;         // endpoints matched now
  int current_count_change = 0;  // since the last event
  int total_count = 0;
};

struct DeadlineMissedStatus {
  int total_count = 0;
  int total_count_change = 0;
};

// On a reader. A writer that dies (kill -9) or stops asserting liveliness shows as alive_count_change < 0.
struct LivelinessChangedStatus {
  int alive_count = 0;
  int not_alive_count = 0;
  int alive_count_change = 0;
  int not_alive_count_change = 0;
  WriterId last_writer;  // the writer whose change this is (same identity as SampleInfo::writer)
};

struct WriterEvents {
  std::function<void(const MatchedStatus&)> on_matched;                 // publication matched
  std::function<void(const DeadlineMissedStatus&)> on_deadline_missed;  // offered deadline missed
  std::function<void(int total_count)> on_liveliness_lost;              // this writer failed its lease
};

struct ReaderEvents {
  std::function<void(const MatchedStatus&)> on_matched;                 // subscription matched
  std::function<void(const DeadlineMissedStatus&)> on_deadline_missed;  // requested deadline missed
  std::function<void(const LivelinessChangedStatus&)> on_liveliness_changed;
  // A writer whose QoS does not match (the DDS policy id: 2 durability, 11 reliability, ...). Unset: a
  // warning naming the topic and the policy.
  std::function<void(int policy_id)> on_incompatible_qos;
};

}  // namespace dtrrt::transport
