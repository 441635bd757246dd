#include "navigation.hpp"

#include <fmt/format.h>

#include <cmath>

namespace dtrrt::navigator {
namespace {

constexpr std::uint8_t kNoPath = 5, kInvalidGoal = 6;

double dist(const Pose& a, const Pose& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

Step Navigation::start(std::vector<Pose> poses, double now_s, const std::string& bad) {
  poses_ = std::move(poses);
  index_ = 0;
  active_ = true;
  canceling_ = false;
  started_ = now_s;
  noPathSince_ = -1.0;
  restSince_ = -1.0;
  if (!bad.empty()) return finishWith(GoalState::kAborted, kErrorUnknown, bad);
  if (poses_.empty()) return finishWith(GoalState::kAborted, kErrorUnknown, "the goal holds no pose");
  return target(0, now_s);
}

Step Navigation::target(std::size_t index, double now_s) {
  index_ = index;
  // A stamp of its own per target, so that the planner's status and refusals name it.
  targetStamp_ = stampOf(now_s);
  if (targetStamp_ == Stamp{}) targetStamp_.nanosec = 1;
  Step s;
  s.send = poses_[index];
  s.target_stamp = targetStamp_;
  s.poses_remaining = static_cast<int>(poses_.size() - index - 1);
  noPathSince_ = -1.0;
  return s;
}

std::string Navigation::whichPose() const {
  return poses_.size() > 1 ? fmt::format("pose {} of {}: ", index_, poses_.size()) : "";
}

Step Navigation::finishWith(GoalState state, std::uint16_t code, std::string msg) {
  active_ = false;
  canceling_ = false;
  Step s;
  s.end = std::make_pair(state, Outcome{code, std::move(msg)});
  return s;
}

Step Navigation::cancel(double now_s, const RobotView& robot) {
  if (!active_) return {};
  canceling_ = true;
  // The planner has no "stop": a target where the robot comes to rest braking brings it to rest there.
  const double ahead = robot.v * std::abs(robot.v) / (2.0 * params_.brake_decel);
  poses_ = {{robot.pose.x + ahead * std::cos(robot.pose.theta),
             robot.pose.y + ahead * std::sin(robot.pose.theta), robot.pose.theta}};
  return target(0, now_s);
}

Step Navigation::step(double now_s, const PlannerView& planner, const RobotView& robot) {
  Step s;
  if (!active_) return s;
  const Pose& goal = poses_[index_];
  s.poses_remaining = static_cast<int>(poses_.size() - index_ - 1);
  s.distance_remaining = robot.heard ? dist(robot.pose, goal) : 0.0;
  for (std::size_t k = index_ + 1; k < poses_.size(); ++k)
    s.distance_remaining += dist(poses_[k - 1], poses_[k]);
  const bool about_this = planner.heard && planner.goal_stamp == targetStamp_;
  s.time_remaining_s = about_this && planner.best_cost_s >= 0.0 ? planner.best_cost_s
                                                                : s.distance_remaining / params_.max_speed;
  const bool still =
      robot.heard && std::abs(robot.v) < params_.rest_speed && std::abs(robot.omega) < params_.rest_turn_rate;
  if (!still) restSince_ = -1.0;
  if (still && restSince_ < 0.0) restSince_ = now_s;
  const bool at_rest = still && now_s - restSince_ >= params_.rest_hold_s;
  if (canceling_) {
    if (at_rest) return finishWith(GoalState::kCanceled, 0, "");
    return s;
  }
  if (planner.heard && planner.refused_goal_stamp == targetStamp_) {
    return finishWith(GoalState::kAborted, kErrorUnknown,
                      whichPose() + "the planner refused it: " + planner.refused_goal_reason);
  }
  if (now_s - started_ > params_.timeout_s) {
    return finishWith(GoalState::kAborted, kErrorTimeout,
                      fmt::format("not reached within the timeout of {:.0f} s ({:.2f} m to go)",
                                  params_.timeout_s, s.distance_remaining));
  }
  if (about_this && (planner.status == kNoPath || planner.status == kInvalidGoal)) {
    if (noPathSince_ < 0.0) noPathSince_ = now_s;
    if (now_s - noPathSince_ > params_.no_path_timeout_s) {
      return finishWith(
          GoalState::kAborted, kErrorUnknown,
          fmt::format("{}no path for {:.0f} s: {}", whichPose(), params_.no_path_timeout_s, planner.reason));
    }
  } else if (about_this) {
    noPathSince_ = -1.0;
  }
  if (!robot.heard || dist(robot.pose, goal) > params_.goal_radius) return s;
  if (index_ + 1 < poses_.size()) {
    Step next = target(index_ + 1, now_s);  // through the pose without stopping: the next target now
    next.distance_remaining = s.distance_remaining;
    next.time_remaining_s = s.time_remaining_s;
    return next;
  }
  if (at_rest) return finishWith(GoalState::kSucceeded, 0, "");
  return s;
}

}  // namespace dtrrt::navigator
