// What the navigator does with one goal (a pose, or poses in order), without DDS: it gives the planner one
// target at a time, moves on to the next pose when the robot reaches the current one, and ends the goal when
// the robot is at rest at the last, when the planner refuses a target or finds no path for too long, or at
// the timeout. Nav2's bt_navigator is the model: a new goal preempts, a cancel brings the robot to rest.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "goal_table.hpp"

namespace dtrrt::navigator {

struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;
};

struct NavigationParams {
  double goal_radius = 0.5;         // m: a pose is reached within this (the planner's exec.goal_radius)
  double rest_speed = 0.05;         // m/s: at rest below this ...
  double rest_turn_rate = 0.1;      // rad/s: ... and this ...
  double rest_hold_s = 0.5;         // s: ... for this long
  double no_path_timeout_s = 15.0;  // the planner finds no path this long: ABORTED
  double timeout_s = 600.0;         // a goal still running after this: ABORTED (TIMEOUT)
  double max_speed = 1.0;           // m/s, for the time remaining when the planner has no estimate yet
  double brake_decel = 0.5;  // m/s^2: a cancel's target is where braking at this brings the robot to rest
};

// The planner's view of the target it was last given (planner_status), and the robot's (controller_status).
struct PlannerView {
  bool heard = false;
  Stamp goal_stamp;         // the target this status is about
  std::uint8_t status = 0;  // dtrrt_msgs PlannerStatus constants
  std::string reason;
  double best_cost_s = -1.0;
  Stamp refused_goal_stamp;  // the last target it refused, and why
  std::string refused_goal_reason;
};
struct RobotView {
  bool heard = false;
  Pose pose;
  double v = 0.0;
  double omega = 0.0;
};

// Nav2 error codes (nav2_msgs NavigateToPose_Result constants, Kilted's names).
inline constexpr std::uint16_t kErrorUnknown = 9000;
inline constexpr std::uint16_t kErrorTimeout = 9003;

struct Step {
  std::optional<Pose> send;  // a new target for the planner (stamped `target_stamp`)
  Stamp target_stamp;
  std::optional<std::pair<GoalState, Outcome>> end;  // the goal ends
  // Feedback.
  double distance_remaining = 0.0;
  double time_remaining_s = 0.0;
  int poses_remaining = 0;
};

class Navigation {
 public:
  explicit Navigation(NavigationParams p) : params_(p) {}

  // A new goal: poses in order (one for NavigateToPose). Returns the first target, or an end at once when
  // the goal is unusable (empty, not finite, a zero quaternion: `bad` names why).
  Step start(std::vector<Pose> poses, double now_s, const std::string& bad = "");
  // The goal is being cancelled: the robot is sent to rest where braking brings it (a target behind it would
  // make it turn back); the goal ends CANCELED once it is at rest.
  Step cancel(double now_s, const RobotView& robot);
  Step step(double now_s, const PlannerView& planner, const RobotView& robot);

  bool active() const { return active_; }
  double startedAt() const { return started_; }
  std::size_t index() const { return index_; }

 private:
  Step target(std::size_t index, double now_s);
  Step finishWith(GoalState state, std::uint16_t code, std::string msg);
  std::string whichPose() const;  // "pose 1 of 3: " for several poses, "" for one

  NavigationParams params_;
  std::vector<Pose> poses_;
  std::size_t index_ = 0;
  bool active_ = false;
  bool canceling_ = false;
  double started_ = 0.0;
  Stamp targetStamp_;
  double noPathSince_ = -1.0;
  double restSince_ = -1.0;
};

}  // namespace dtrrt::navigator
