// The one place where the mapping process converts between wire messages and its value types.
#pragma once

#include <optional>
#include <string>

#include "dtrrt/core/types.hpp"
#include "dtrrt/mapping/obstacle_layer.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::mapping {

Scan toScan(const msgs::sensor_msgs::LaserScan& msg);

// The robot pose in a message; nullopt when it is not finite (a bad quaternion included).
std::optional<core::Pose2> poseOf(const msgs::geometry_msgs::Pose& pose);

// Composes the robot pose with the laser's mounting pose.
core::Pose2 sensorPose(const core::Pose2& robot, const core::Pose2& mount);

msgs::nav_msgs::OccupancyGrid toMapMessage(const ObstacleLayer& layer, const std::string& frame_id,
                                           const msgs::builtin_interfaces::Time& load_time);

msgs::map_msgs::OccupancyGridUpdate toUpdateMessage(const GridPatch& patch, const std::string& frame_id);

}  // namespace dtrrt::mapping
