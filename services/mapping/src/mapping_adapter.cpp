#include "mapping_adapter.hpp"

#include <cmath>

#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::mapping {

Scan toScan(const msgs::sensor_msgs::LaserScan& msg) {
  Scan s;
  s.angle_min = msg.angle_min;
  s.angle_max = msg.angle_max;
  s.angle_increment = msg.angle_increment;
  s.range_min = msg.range_min;
  s.range_max = msg.range_max;
  s.ranges = msg.ranges;
  return s;
}

std::optional<core::Pose2> poseOf(const msgs::geometry_msgs::Pose& pose) {
  const double yaw = runtime::yawOf(pose.orientation);
  if (!std::isfinite(pose.position.x) || !std::isfinite(pose.position.y) || !std::isfinite(yaw)) {
    return std::nullopt;
  }
  return core::Pose2{pose.position.x, pose.position.y, yaw};
}

core::Pose2 sensorPose(const core::Pose2& robot, const core::Pose2& mount) {
  const double c = std::cos(robot.theta);
  const double s = std::sin(robot.theta);
  return {robot.x + c * mount.x - s * mount.y, robot.y + s * mount.x + c * mount.y,
          robot.theta + mount.theta};
}

msgs::nav_msgs::OccupancyGrid toMapMessage(const ObstacleLayer& layer, const std::string& frame_id,
                                           const msgs::builtin_interfaces::Time& load_time) {
  const core::OccupancyGrid& g = layer.geometry();
  msgs::nav_msgs::OccupancyGrid msg;
  msg.header.stamp = runtime::wallNow();
  msg.header.frame_id = frame_id;
  msg.info.map_load_time = load_time;
  msg.info.resolution = static_cast<float>(g.resolution);
  msg.info.width = static_cast<std::uint32_t>(g.width);
  msg.info.height = static_cast<std::uint32_t>(g.height);
  msg.info.origin.position.x = g.origin.x;
  msg.info.origin.position.y = g.origin.y;
  msg.info.origin.orientation = runtime::quaternionFromYaw(g.origin.theta);
  msg.data = layer.merged();
  return msg;
}

msgs::map_msgs::OccupancyGridUpdate toUpdateMessage(const GridPatch& patch, const std::string& frame_id) {
  msgs::map_msgs::OccupancyGridUpdate msg;
  msg.header.stamp = runtime::wallNow();
  msg.header.frame_id = frame_id;
  msg.x = patch.box.x;
  msg.y = patch.box.y;
  msg.width = static_cast<std::uint32_t>(patch.box.width);
  msg.height = static_cast<std::uint32_t>(patch.box.height);
  msg.data = patch.data;
  return msg;
}

}  // namespace dtrrt::mapping
