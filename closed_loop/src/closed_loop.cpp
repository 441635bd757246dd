#include "dtrrt/closed_loop/closed_loop.hpp"

#include <cmath>

namespace dtrrt::closed_loop {
namespace {

controller::ControllerParams controllerParams(controller::ControllerParams p,
                                              const core::RobotLimits& limits) {
  p.onboard.limits = limits;
  return p;
}

sim::BaseParams baseParams(sim::BaseParams p, const core::RobotLimits& limits, bool ideal) {
  p.limits = limits;
  p.ideal = ideal;
  return p;
}

}  // namespace

ClosedLoop::ClosedLoop(const core::RobotLimits& limits, const core::OccupancyGrid& grid,
                       std::vector<sim::Shape> unknown, const core::State& start, LoopOptions options)
    : limits_(limits),
      options_(std::move(options)),
      exec_(limits, options_.planner, options_.exec, options_.seed),
      controller_(controllerParams(options_.controller, limits)),
      base_(baseParams(options_.base, limits, options_.idealBase), start),
      field_(std::make_shared<core::DistanceField>(grid)),
      world_(std::make_unique<sim::World>(field_, std::move(unknown))),
      mapToOdomTruth_(core::poseOf(start)) {
  (void)exec_.setMap(grid);
  controller_.onOdometry({now_, base_.odometry()});
  controller_.onMapToOdom(mapToOdomTruth_, now_);
}

double ClosedLoop::clearance() const {
  return world_->clearance({truth().x, truth().y}, now_ - kT0) - limits_.radius;
}

void ClosedLoop::step() {
  controller_.onOdometry({now_, base_.odometry()});
  if (tick_ % options_.localizationEvery == 0) {
    // The localization stand-in: map -> odom from the truth, as a perfect estimator would publish it.
    mapToOdomTruth_ = core::mapToOdom(core::poseOf(truth()), core::poseOf(base_.odometry()));
    controller_.onMapToOdom(mapToOdomTruth_, now_);
  }
  if (tick_ % options_.plannerEvery == 0) plannerCycle();
  if (options_.controller.collisionMonitor && tick_ % options_.scanEvery == 0) scan();
  if (tick_ % options_.controllerEvery == 0) controllerCycle();
  base_.step(now_, options_.dt);
  now_ += options_.dt;
  ++tick_;
}

void ClosedLoop::plannerCycle() {
  // The robot as the planner node places it: odometry composed with the latest map -> odom.
  core::State robot = base_.odometry();
  const core::Pose2 p = core::compose(mapToOdomTruth_, core::poseOf(robot));
  robot.x = p.x;
  robot.y = p.y;
  robot.theta = p.theta;
  core::StopPredicate stop;
  if (makeStop_) {
    stop = makeStop_();
  } else {
    auto budget = std::make_shared<int>(300);
    stop = [budget] { return --*budget < 0; };
  }
  auto traj = exec_.cycle(now_, planner::RobotFeedback{robot, now_}, correction_, stop);
  correction_.reset();
  cycleStatus_ = exec_.status().reason;
  exec_.improve(now_, stop);
  if (!traj) return;
  lastTrajectory_ = *traj;
  if (onTrajectory_) onTrajectory_(*traj);
  // As on the wire: stamped when sent, points relative to the stamp (the robot checks the clocks with it).
  controller::TimedTrajectory timed{*traj, now_, ++trajectoryId_};
  for (auto& q : timed.trajectory.points) q.t -= now_;
  if (auto ok = controller_.onTrajectory(std::move(timed), "map", now_); !ok) {
    ++refusals_;
    lastRefusal_ = ok.error();
  }
}

void ClosedLoop::controllerCycle() {
  const double period = options_.dt * options_.controllerEvery;
  const core::Velocity cmd = controller_.step(now_, period);
  (void)base_.command(cmd, now_, now_);
}

void ClosedLoop::scan() {
  controller::ScanSample s;
  s.stamp = now_;
  const core::State& t = truth();
  for (int k = 0; k < options_.scanBeams; ++k) {
    const double a = 2.0 * core::kPi * k / options_.scanBeams;
    const double r = world_->rayCast({t.x, t.y}, t.theta + a, options_.scanRange, now_ - kT0);
    if (r < options_.scanRange) s.points.push_back({r * std::cos(a), r * std::sin(a)});
  }
  controller_.onScan(std::move(s));
}

}  // namespace dtrrt::closed_loop
