#pragma once
// The planner's executive, the onboard controller and the simulated base in one loop on simulated time, with
// no DDS: what the node set does, step by step and repeatable. The base takes the controller's commands
// through its delay, lag and limiter and reports drifting odometry; a localization stand-in gives the
// controller map -> odom from the truth; the planner gets the robot placed in the map as the node gets it
// (map -> odom composed with odometry). The closed-loop tests and the budget benchmark drive it.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "base_model.hpp"
#include "controller.hpp"
#include "executive.hpp"
#include "world.hpp"

namespace dtrrt::closed_loop {

struct LoopOptions {
  planner::ExecutiveParams exec;
  core::PlannerParams planner;
  std::uint64_t seed = 7;
  sim::BaseParams base;  // base.limits is set from the robot
  bool idealBase = false;
  controller::ControllerParams controller;  // controller.onboard.limits is set from the robot
  double dt = 0.01;                         // s per simulation step
  int plannerEvery = 10;                    // steps per planner cycle (100 ms)
  int controllerEvery = 2;                  // steps per controller cycle (50 Hz)
  int localizationEvery = 5;                // steps per map -> odom update (20 Hz)
  int scanEvery = 10;  // steps per laser scan (10 Hz), for the collision monitor when it is on
  int scanBeams = 360;
  double scanRange = 8.0;
};

class ClosedLoop {
 public:
  /// `grid`: the planner's map; `unknown`: shapes in the world the planner's map lacks.
  ClosedLoop(const core::RobotLimits& limits, const core::OccupancyGrid& grid,
             std::vector<sim::Shape> unknown, const core::State& start, LoopOptions options = {});

  /// One simulation step. The planner's cycle plans until `stop` (set per cycle with setPlannerStop).
  void step();
  /// A planner cycle's growth budget: called once per cycle, returns that cycle's stop predicate.
  void setPlannerStop(std::function<core::StopPredicate()> makeStop) { makeStop_ = std::move(makeStop); }
  /// Called with each trajectory the planner publishes (absolute times), before the controller gets it.
  void onTrajectory(std::function<void(const core::Trajectory&)> f) { onTrajectory_ = std::move(f); }
  /// A localization correction (the map frame moved by `transform`), handed to the next planner cycle.
  void correct(const core::Pose2& transform) { correction_ = planner::Correction{transform}; }

  double now() const { return now_; }
  const core::State& truth() const { return base_.truth(); }
  planner::Executive& exec() { return exec_; }
  controller::Controller& controller() { return controller_; }
  sim::BaseModel& base() { return base_; }
  const sim::World& world() const { return *world_; }
  const core::Trajectory& lastTrajectory() const { return lastTrajectory_; }
  /// The planner's status reason as the node publishes it: after its cycle, before growth.
  const std::string& cycleStatus() const { return cycleStatus_; }
  /// The world's clearance from the robot's disc now (negative: in contact).
  double clearance() const;
  /// Trajectories the controller refused, with the last reason.
  int refusals() const { return refusals_; }
  const std::string& lastRefusal() const { return lastRefusal_; }

  static constexpr double kT0 = 1000.0;

 private:
  void plannerCycle();
  void controllerCycle();
  void scan();

  core::RobotLimits limits_;
  LoopOptions options_;
  planner::Executive exec_;
  controller::Controller controller_;
  sim::BaseModel base_;
  std::shared_ptr<core::DistanceField> field_;
  std::unique_ptr<sim::World> world_;
  core::Pose2 mapToOdomTruth_;
  double now_ = kT0;
  long tick_ = 0;
  std::function<core::StopPredicate()> makeStop_;
  std::function<void(const core::Trajectory&)> onTrajectory_;
  std::optional<planner::Correction> correction_;
  core::Trajectory lastTrajectory_;
  std::string cycleStatus_;
  std::uint64_t trajectoryId_ = 0;
  int refusals_ = 0;
  std::string lastRefusal_;
};

}  // namespace dtrrt::closed_loop
