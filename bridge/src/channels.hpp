// The channels the bridge advertises: one per thing a viewer shows, with the schema it is decoded with.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dtrrt::bridge {

// Channel ids are these values; the order is the advertise order.
enum class Channel : std::uint32_t {
  kMap = 1,
  kTf,
  kRobotPose,
  kTrajectory,
  kPlan,
  kTrees,
  kScan,
  kPlannerStatus,
  kSimStatus,
  kControllerStatus,
};
inline constexpr std::uint32_t kChannelCount = 10;

struct ChannelSpec {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;        // protobuf or json
  std::string schemaName;      // foxglove.Grid, ...
  std::string schemaEncoding;  // protobuf (a base64 FileDescriptorSet) or jsonschema
  std::string schema;
};

// Every channel, its schema filled in from the FileDescriptorSets built with the bridge.
const std::vector<ChannelSpec>& channelSpecs();
const ChannelSpec* findChannel(std::uint32_t id);

std::string base64(std::string_view bytes);

}  // namespace dtrrt::bridge
