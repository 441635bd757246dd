#include "channels.hpp"

#include <stdexcept>

#include "embedded_files.hpp"

namespace dtrrt::bridge {
namespace {

std::string fileDescriptorSet(std::string_view schemaName) {
  for (const auto& f : schemas::embeddedFiles()) {
    if (f.name == schemaName) return base64(f.data);
  }
  // A build without the schema is a build defect, not something a user can cause.
  throw std::logic_error("no FileDescriptorSet was built for " + std::string(schemaName));
}

ChannelSpec protobufChannel(Channel id, std::string topic, std::string schemaName) {
  ChannelSpec c;
  c.id = static_cast<std::uint32_t>(id);
  c.topic = std::move(topic);
  c.encoding = "protobuf";
  c.schemaEncoding = "protobuf";
  c.schema = fileDescriptorSet(schemaName);
  c.schemaName = std::move(schemaName);
  return c;
}

ChannelSpec jsonChannel(Channel id, std::string topic, std::string schemaName, std::string jsonSchema) {
  ChannelSpec c;
  c.id = static_cast<std::uint32_t>(id);
  c.topic = std::move(topic);
  c.encoding = "json";
  c.schemaEncoding = "jsonschema";
  c.schemaName = std::move(schemaName);
  c.schema = std::move(jsonSchema);
  return c;
}

const char* kPlannerStatusSchema = R"({"type":"object","properties":{
"status":{"type":"string"},"status_code":{"type":"integer"},"reason":{"type":"string"},
"goal_reached":{"type":"boolean"},"plan_time_s":{"type":"number"},"best_cost_s":{"type":"number"},
"cpu_percent":{"type":"number"},"growth_budget_s":{"type":"number"},
"elapsed_s":{"type":"number"},"iterations":{"type":"integer"},"replans":{"type":"integer"},
"workspace_nodes":{"type":"integer"},"state_nodes":{"type":"integer"},"refused_inputs":{"type":"integer"},
"last_refusal":{"type":"string"},"refused_goal_reason":{"type":"string"}}})";

const char* kSimStatusSchema = R"({"type":"object","properties":{
"collisions":{"type":"integer"},"v":{"type":"number"},"omega":{"type":"number"},
"min_clearance":{"type":"number"},"odom_error_m":{"type":"number"},"timed_out":{"type":"boolean"},
"commands":{"type":"integer"}}})";

const char* kControllerStatusSchema = R"({"type":"object","properties":{
"mode":{"type":"string"},"reason":{"type":"string"},"protective_stop":{"type":"boolean"},
"protective_stops":{"type":"integer"},"base_fault":{"type":"boolean"},"cmd_v":{"type":"number"},
"cmd_omega":{"type":"number"},"cross_track_error":{"type":"number"},"along_track_error":{"type":"number"},
"clock_offset_s":{"type":"number"},"clock_skewed":{"type":"boolean"},"refused_trajectories":{"type":"integer"},
"last_refusal":{"type":"string"}}})";

}  // namespace

const std::vector<ChannelSpec>& channelSpecs() {
  static const std::vector<ChannelSpec> specs{
      protobufChannel(Channel::kMap, "/map", "foxglove.Grid"),
      protobufChannel(Channel::kTf, "/tf", "foxglove.FrameTransform"),
      protobufChannel(Channel::kRobotPose, "/robot_pose", "foxglove.PoseInFrame"),
      protobufChannel(Channel::kTrajectory, "/trajectory", "foxglove.PosesInFrame"),
      protobufChannel(Channel::kPlan, "/plan", "foxglove.PosesInFrame"),
      protobufChannel(Channel::kTrees, "/trees", "foxglove.SceneUpdate"),
      protobufChannel(Channel::kScan, "/scan", "foxglove.LaserScan"),
      jsonChannel(Channel::kPlannerStatus, "/planner_status", "dtrrt_msgs/PlannerStatus",
                  kPlannerStatusSchema),
      jsonChannel(Channel::kSimStatus, "/sim_status", "dtrrt_msgs/SimStatus", kSimStatusSchema),
      jsonChannel(Channel::kControllerStatus, "/controller_status", "dtrrt_msgs/ControllerStatus",
                  kControllerStatusSchema),
  };
  return specs;
}

const ChannelSpec* findChannel(std::uint32_t id) {
  const auto& specs = channelSpecs();
  if (id < 1 || id > specs.size()) return nullptr;
  return &specs[id - 1];
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                   (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) | std::uint8_t(bytes[i + 2]);
    for (int shift : {18, 12, 6, 0}) out += kAlphabet[(n >> shift) & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (rest == 2) n |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += rest == 2 ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace dtrrt::bridge
