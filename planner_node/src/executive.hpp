#pragma once

#include "dtrrt/expected.hpp"
// The planner node's logic, without DDS: it owns the DT-RRT planner and the timeline of the trajectory the
// robot is executing, and turns map, goal and robot feedback into the trajectory to publish at each control
// cycle (Algorithm II at a control-cycle cadence).
//
// Timeline: the robot executes `plan_` (absolute times). Its part up to `rootTime_` is committed: the
// planner's tree root is the state at rootTime_. The part after it is the current best branch of the tree,
// which may change at every cycle. Shortly before the robot reaches the root, UpdateTargetTrajectory branches
// the trees at the next segment end and the commitment moves forward.
//
// Whenever the executive stops extending the plan (arrival, a goal that needs a start from rest, no path),
// the plan ends at rest on a braking tail that was checked against the map: the robot is never left moving
// on a trajectory that nobody extends. A goal counts as reached when the robot rests in the goal region, or
// brakes to rest on a checked trajectory that ends there. A refused goal never cancels the goal in force.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/core/dtrrt.hpp"

namespace dtrrt::planner {

struct ExecutiveParams {
  double lookahead_s = 0.4;       // branch when the robot is this close (in time) to the root
  double start_delay_s = 0.1;     // a first trajectory starts this far in the future (transport latency)
  double initial_budget_s = 1.0;  // from rest, wait this long for a trajectory that reaches the goal
  double no_path_after_s = 10.0;  // report "no path" after this long without one
  // A localization correction moves the trees (TranslateTree) only when it jumps by this much in one cycle:
  // the steady corrections that make up for the odometry's drift, and the estimate's own noise, move the
  // robot's placement smoothly, the tracker follows them, and moving the trees for them would shift every
  // planned state against the walls it was checked against.
  double translate_threshold_m = 0.1;
  double translate_threshold_rad = 0.1;
  // A localization correction larger than this is a relocalisation: brake and plan again from rest.
  double max_correction_m = 0.5;
  double max_correction_rad = 0.5;
  double at_rest_v = 0.02;  // m/s and rad/s under which the robot counts as at rest
  double goal_radius = 0.5;
  // A start whose disc overlaps the map's obstacles by at most this much (a robot that braked hard by an
  // obstacle the laser has just added) is first moved clear, along the distance field's gradient.
  double escape_depth = 0.12;
  double escape_speed = 0.2;  // m/s
  // From rest, a tree that still holds only its root after this long means no edge leaves the start: the
  // executive says why (which check fails, the clearance and the nearest obstacle), turns the robot once on
  // the spot (a disc turning in place sweeps nothing new) so that the laser sees all around, and then
  // reports the robot boxed in while it goes on trying.
  double stuck_after_s = 1.0;
  // The planner plans with these shares of the robot's turn-rate, angular and linear acceleration limits, so
  // that the onboard tracker keeps some authority to correct errors (a plan at the limits cannot be tracked).
  double turn_margin = 0.8;
  double accel_margin = 0.9;
};

/// The limits the planner plans with: the robot's, less the tracking margins.
core::RobotLimits planningLimits(const core::RobotLimits& robot, const ExecutiveParams& exec);

enum class Phase { Idle, WaitingForRest, Planning, Executing, Arrived };
const char* toString(Phase phase);

struct RobotFeedback {
  core::State state;
  double stamp = 0.0;  // s
};

/// How the localization moved the robot in the map since the last cycle: the rigid transform of the map frame
/// that takes the old placement to the new one (map -> odom after it, composed with the inverse of before).
struct Correction {
  core::Pose2 transform;
};

/// What the status message reports.
struct ExecutiveStatus {
  enum class Code {
    Idle,
    Planning,
    PathFound,
    Partial,
    GoalReached,
    NoPath,
    InvalidGoal,
    InvalidStart,
    NoMap
  };
  Code code = Code::Idle;
  std::string reason;
  bool goalReached = false;  // the best trajectory ends in the goal region
  double planTime = -1.0;    // s from the goal to the first trajectory that reaches it
  double elapsed = 0.0;      // s of planning on this goal
  double bestCost = -1.0;    // s, travel time of the best trajectory from the root
  std::uint64_t iterations = 0;
  std::size_t workspaceNodes = 0;
  std::size_t stateNodes = 0;
  std::uint64_t planId = 0;          // request id of the goal in force
  std::uint64_t replans = 0;         // UpdateTargetTrajectory calls on this goal
  std::uint64_t refusedRequest = 0;  // request id of the last goal refused (0: none)
  std::string refusedReason;
};

class Executive {
 public:
  Executive(const core::RobotLimits& limits, const core::PlannerParams& params, ExecutiveParams exec,
            std::uint64_t seed);

  Expected<void> setMap(const core::OccupancyGrid& grid);
  Expected<void> applyPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data);
  /// Takes a new goal request; it is checked against the map at the next cycle. A goal that fails the check
  /// is refused like one that could not be read, and the goal in force stays.
  void setGoal(const core::Goal& goal, std::uint64_t requestId, double now);
  /// A goal that could not even be read (NaN, not a unit quaternion, wrong frame): reported in the status;
  /// the goal in force, if any, stays in force.
  void refuseGoal(const std::string& reason, std::uint64_t requestId);
  /// Why the next cycle has no robot feedback (no odometry, stale, no map -> odom): a pending goal says so.
  void noRobot(const std::string& why) { noRobotReason_ = why; }

  /// One control cycle: returns the trajectory to publish, if any (absolute times). While the robot drives it
  /// only branches and extracts (so that the trajectory goes out at once); from rest it plans until `stop`.
  std::optional<core::Trajectory> cycle(double now, const std::optional<RobotFeedback>& robot,
                                        const std::optional<Correction>& correction,
                                        const core::StopPredicate& stop);
  /// The rest of the cycle, after publishing: grows and improves the trees until `stop` (Algorithm I).
  void improve(double now, const core::StopPredicate& stop);

  const ExecutiveStatus& status() const { return status_; }
  Phase phase() const { return phase_; }
  /// Absolute time up to which the published trajectory is committed (the tree root's time).
  double committedUntil() const { return rootTime_; }
  bool hasMap() const { return hasMap_; }
  core::TreeView trees() const { return planner_->treeView(); }
  std::uint64_t seed() const { return planner_->seed(); }

 private:
  void takePendingGoal(double now, const RobotFeedback& robot);
  void startFromRest(double now, const RobotFeedback& robot);
  bool escapeFromObstacle(double now, const core::State& start);
  /// A turn on the spot through a full circle from `start` (at rest), then back to waiting for rest.
  void turnOnTheSpot(double now, const core::State& start);
  /// Why no edge leaves `start`: its clearance and nearest obstacle, and what the edges toward 16 directions
  /// ran into (executive_diagnose.cpp).
  std::string whyNothingLeaves(const core::State& start) const;
  void noteStuck(double now);
  bool finishInGoal(double now);
  void settle(double now, const std::string& reason);
  /// Braking at the planning limits from p to rest (times continue p's); brakingFrom also checks it.
  core::Trajectory brakingTail(const core::TrajectoryPoint& p) const;
  std::optional<core::Trajectory> brakingFrom(const core::TrajectoryPoint& p) const;
  bool restOfPlanIsFree(double now) const;
  void planFromRest(double now, const core::StopPredicate& stop);
  void execute(double now, const std::optional<RobotFeedback>& robot);
  /// Algorithm II at the root, the trees first moved by the corrections gathered since the last branch.
  void branch(double now);
  void adoptBest();
  bool committedPartIsFree(double now) const;
  void brakeNow(double now, const std::string& reason);
  void noteResult(const core::PlanResult& r, double now);
  core::PlanResult timedSolve(const core::StopPredicate& stop);
  core::State stateAt(double t) const;
  bool offPlan(const core::State& robot, double now) const;

  core::RobotLimits limits_;
  core::PlannerParams params_;
  ExecutiveParams exec_;
  std::unique_ptr<core::DtRrtPlanner> planner_;
  bool hasMap_ = false;
  bool hasGoal_ = false;
  bool goalPending_ = false;
  core::Goal goal_;
  core::Goal pendingGoal_;
  std::uint64_t pendingRequest_ = 0;
  core::State rootState_;
  double goalTime_ = 0.0;
  Phase phase_ = Phase::Idle;
  core::Trajectory plan_;  // absolute times
  double rootTime_ = 0.0;
  double lastSolveS_ = 0.0;
  bool escaping_ = false;         // plan_ moves the robot clear of an obstacle (checked by its own rule)
  bool turnedOnTheSpot_ = false;  // the one look around of this goal is done (or under way)
  double planningSince_ = 0.0;    // when the tree was last set up from rest
  ExecutiveStatus status_;
  std::string noRobotReason_ = "waiting for odometry";
  std::optional<core::Pose2> pendingCorrection_;  // gathered since the last branch (TranslateTree)
};

}  // namespace dtrrt::planner
