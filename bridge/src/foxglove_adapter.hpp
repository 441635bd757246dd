// The one conversion point between the wire types (IDL) and Foxglove's schemas, both ways: DDS samples become
// serialized Foxglove messages, and a client's goal becomes the PoseStamped that rviz2 would send.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dtrrt/expected.hpp"
#include "dtrrt/transport/messages.hpp"
#include "ws_protocol.hpp"

namespace dtrrt::bridge {

namespace msgs = dtrrt::msgs;

// The map's frame and extent, to check goals against.
struct MapExtent {
  std::string frameId = "map";
  double originX = 0.0;
  double originY = 0.0;
  double width = 0.0;   // m
  double height = 0.0;  // m
};
MapExtent extentOf(const msgs::nav_msgs::OccupancyGrid& map);

// Applies a map patch in place, after checking that it fits the map. "" / error naming what is wrong.
Expected<void> patchMap(msgs::nav_msgs::OccupancyGrid& map,
                        const msgs::map_msgs::OccupancyGridUpdate& update);

// Each returns a serialized Foxglove protobuf message.
std::string gridMessage(const msgs::nav_msgs::OccupancyGrid& map);  // foxglove.Grid
std::string frameTransformMessage(const msgs::geometry_msgs::PoseWithCovarianceStamped& pose,
                                  const std::string& childFrame);  // foxglove.FrameTransform
std::string poseInFrameMessage(
    const msgs::geometry_msgs::PoseWithCovarianceStamped& pose);  // foxglove.PoseInFrame
std::string trajectoryMessage(const msgs::dtrrt_msgs::Trajectory& trajectory,
                              const std::string& frameId);  // foxglove.PosesInFrame
std::string pathMessage(const msgs::nav_msgs::Path& path);  // foxglove.PosesInFrame
// foxglove.SceneUpdate with entities workspace_tree and state_tree (LINE_LIST each), at most maxPoints
// line points in all, so that a huge tree cannot make a huge frame.
std::string treesMessage(const msgs::dtrrt_msgs::PlannerTrees& trees, const std::string& frameId,
                         std::size_t maxPoints);
// foxglove.LaserScan in the robot's frame, placed at the laser's mount (base_link -> laser).
std::string laserScanMessage(const msgs::sensor_msgs::LaserScan& scan, const std::string& robotFrame,
                             const msgs::geometry_msgs::Transform& mount);
std::string plannerStatusJson(const msgs::dtrrt_msgs::PlannerStatus& status);
std::string simStatusJson(const msgs::dtrrt_msgs::SimStatus& status);
std::string controllerStatusJson(const msgs::dtrrt_msgs::ControllerStatus& status);

// A client's goal (foxglove.PoseInFrame in json or protobuf, or geometry_msgs/msg/PoseStamped in json) as the
// goal_pose message. Refused, with the field named: not decodable, not finite, not a unit quaternion, another
// frame than the map's, or outside the map (when one is known).
Expected<msgs::geometry_msgs::PoseStamped> goalFromClient(const ClientPublish& message,
                                                          const std::optional<MapExtent>& map);

}  // namespace dtrrt::bridge
