// What the nodes do with a sample once the vendor has deserialized it and the transport has converted it to
// the app type: every conversion and check that any node applies to that topic. Shared by both vendors'
// targets (dds_fastdds.cpp, dds_cyclonedds.cpp), which differ only in how the CDR bytes are decoded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>

#include "dtrrt/transport/messages.hpp"

namespace dtrrt::fuzz {

// The message types the nodes subscribe to; an input's first byte picks one (modulo the count), the rest is
// the serialized payload with its 4-byte encapsulation header, as it arrives in a DATA submessage.
#define DTRRT_FUZZ_TOPICS(X)                  \
  X(nav_msgs, OccupancyGrid)                  \
  X(map_msgs, OccupancyGridUpdate)            \
  X(geometry_msgs, PoseStamped)               \
  X(nav_msgs, Odometry)                       \
  X(geometry_msgs, PoseWithCovarianceStamped) \
  X(sensor_msgs, LaserScan)                   \
  X(dtrrt_msgs, Trajectory)                   \
  X(nav_msgs, Path)                           \
  X(dtrrt_msgs, PlannerTrees)                 \
  X(dtrrt_msgs, PlannerStatus)                \
  X(dtrrt_msgs, SimStatus)                    \
  X(tf2_msgs, TFMessage)                      \
  X(geometry_msgs, Twist)                     \
  X(geometry_msgs, TwistStamped)              \
  X(dtrrt_msgs, ControllerStatus)

// The first byte of an input for each type (what the seed generator writes).
enum class Topic : std::uint8_t {
#define DTRRT_FUZZ_ENUM_(pkg, T) pkg##_##T,
  DTRRT_FUZZ_TOPICS(DTRRT_FUZZ_ENUM_)
#undef DTRRT_FUZZ_ENUM_
};

#define DTRRT_FUZZ_CONSUME_(pkg, T) void consume(const msgs::pkg::T& msg);
DTRRT_FUZZ_TOPICS(DTRRT_FUZZ_CONSUME_)
#undef DTRRT_FUZZ_CONSUME_

// Decodes the payload with Vendor::decode<A>(bytes, size, A&) -> bool for the type the first byte picks, and
// hands what decoded to consume().
template <class Vendor>
void dispatch(const std::uint8_t* data, std::size_t size) {
  using Fn = void (*)(const std::uint8_t*, std::size_t);
#define DTRRT_FUZZ_ENTRY_(pkg, T)                                           \
  [](const std::uint8_t* bytes, std::size_t n) {                            \
    msgs::pkg::T msg;                                                       \
    if (Vendor::template decode<msgs::pkg::T>(bytes, n, msg)) consume(msg); \
  },
  static constexpr Fn kTopics[] = {DTRRT_FUZZ_TOPICS(DTRRT_FUZZ_ENTRY_)};
#undef DTRRT_FUZZ_ENTRY_
  if (size == 0) return;
  kTopics[data[0] % std::size(kTopics)](data + 1, size - 1);
}

}  // namespace dtrrt::fuzz
