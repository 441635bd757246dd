#include "navigator_adapter.hpp"

#include <cmath>

namespace dtrrt::navigator {

Pose poseOf(const msgs::geometry_msgs::PoseStamped& msg, const std::string& frame_id, std::string& bad) {
  const auto& p = msg.pose.position;
  const auto& q = msg.pose.orientation;
  Pose out{p.x, p.y, 0.0};
  const double n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(n)) {
    bad = "the goal pose holds a NaN or infinite value";
  } else if (n < 1e-12) {
    bad = "the goal's orientation is a zero quaternion";
  } else if (!msg.header.frame_id.empty() && msg.header.frame_id != frame_id) {
    bad = "the goal is in frame '" + msg.header.frame_id + "': this navigator plans in '" + frame_id + "'";
  } else {
    out.theta = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  }
  return out;
}

msgs::geometry_msgs::PoseStamped targetMsg(const Pose& pose, Stamp stamp, const std::string& frame_id) {
  msgs::geometry_msgs::PoseStamped m;
  m.header.stamp.sec = stamp.sec;
  m.header.stamp.nanosec = stamp.nanosec;
  m.header.frame_id = frame_id;
  m.pose.position.x = pose.x;
  m.pose.position.y = pose.y;
  m.pose.orientation.z = std::sin(pose.theta / 2.0);
  m.pose.orientation.w = std::cos(pose.theta / 2.0);
  return m;
}

PlannerView plannerView(const msgs::dtrrt_msgs::PlannerStatus& s) {
  PlannerView v;
  v.heard = true;
  v.goal_stamp = {s.goal_stamp.sec, s.goal_stamp.nanosec};
  v.status = s.status;
  v.reason = s.reason;
  v.best_cost_s = s.best_cost_s;
  v.refused_goal_stamp = {s.refused_goal_stamp.sec, s.refused_goal_stamp.nanosec};
  v.refused_goal_reason = s.refused_goal_reason;
  return v;
}

RobotView robotView(const msgs::dtrrt_msgs::ControllerStatus& s) {
  return {true, {s.x, s.y, s.theta}, s.v, s.omega};
}

msgs::geometry_msgs::PoseStamped currentPose(const RobotView& robot, double now_s,
                                             const std::string& frame_id) {
  return targetMsg(robot.pose, stampOf(now_s), frame_id);
}

msgs::builtin_interfaces::Duration duration(double seconds) {
  const Stamp s = stampOf(std::max(0.0, seconds));
  msgs::builtin_interfaces::Duration d;
  d.sec = s.sec;
  d.nanosec = s.nanosec;
  return d;
}

}  // namespace dtrrt::navigator
