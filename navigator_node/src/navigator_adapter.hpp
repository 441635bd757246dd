// The one conversion point between the wire types and the navigator's own.
#pragma once

#include <string>
#include <vector>

#include "dtrrt/transport/messages.hpp"
#include "navigation.hpp"

namespace dtrrt::navigator {

// A goal pose as the navigation takes it; `bad` names what is wrong with it (empty when nothing is).
Pose poseOf(const msgs::geometry_msgs::PoseStamped& msg, const std::string& frame_id, std::string& bad);
msgs::geometry_msgs::PoseStamped targetMsg(const Pose& pose, Stamp stamp, const std::string& frame_id);
PlannerView plannerView(const msgs::dtrrt_msgs::PlannerStatus& s);
RobotView robotView(const msgs::dtrrt_msgs::ControllerStatus& s);
msgs::geometry_msgs::PoseStamped currentPose(const RobotView& robot, double now_s,
                                             const std::string& frame_id);
msgs::builtin_interfaces::Duration duration(double seconds);

}  // namespace dtrrt::navigator
