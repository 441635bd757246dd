// The closed loop (dtrrt/closed_loop) for the tests: the executive plans at the control cycle with a fixed
// iteration budget (results do not depend on the machine's speed), the controller tracks what it publishes
// on the imperfect base's odometry, and the world and every published trajectory are checked at each step.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "dtrrt/closed_loop/closed_loop.hpp"
#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "world.hpp"

namespace dtrrt::testing {

/// The defaults of the tests: the base with its imperfections (delay, lag, 1 % encoder error), no collision
/// monitor (the executive is what is tested).
inline closed_loop::LoopOptions rigOptions(planner::ExecutiveParams exec, bool idealBase = false) {
  closed_loop::LoopOptions o;
  o.exec = exec;
  o.idealBase = idealBase;
  o.controller.collisionMonitor = false;
  return o;
}

class LoopRig {
 public:
  LoopRig(const std::string& scenarioFile, const std::vector<sim::Shape>& unknown,
          planner::ExecutiveParams execParams = {}, bool idealBase = false)
      : loaded_(core::loadScenarioWithMap(scenarioFile)) {
    EXPECT_TRUE(loaded_.ok()) << loaded_.error();
    const auto& sc = loaded_->scenario;
    state = {sc.start.x, sc.start.y, sc.start.theta, 0.0, 0.0};
    loop_ = std::make_unique<closed_loop::ClosedLoop>(limits_, loaded_->grid, unknown, state,
                                                      rigOptions(execParams, idealBase));
    field_ = std::make_shared<core::DistanceField>(loaded_->grid);
    knownWorld_ = std::make_unique<sim::World>(field_, std::vector<sim::Shape>{});
    lowerBound = eval::lowerBound(*field_, {sc.start.x, sc.start.y}, sc.goal, limits_.radius, limits_.maxV,
                                  limits_.maxAccel)
                     .time;
    loop_->setPlannerStop([this] {
      auto budget = std::make_shared<int>(iterationsPerCycle);
      return core::StopPredicate([budget] { return --*budget < 0; });
    });
    loop_->onTrajectory([this](const core::Trajectory& t) { checkPublished(t); });
  }

  const core::Scenario& scenario() const { return loaded_->scenario; }
  const core::OccupancyGrid& grid() const { return loaded_->grid; }
  planner::Executive& exec() { return loop_->exec(); }
  closed_loop::ClosedLoop& loop() { return *loop_; }
  const core::RobotLimits& limits() const { return limits_; }

  /// One 10 ms simulation step; every tenth step is a planner cycle.
  void step() {
    loop_->step();
    now = loop_->now();
    state = loop_->truth();
    cycleStatus = loop_->cycleStatus();
    lastStatus = exec().status().reason;
    const auto& traj = loop_->lastTrajectory().points;
    if (!traj.empty() && now <= traj.back().t) {
      const auto it = std::find_if(traj.begin(), traj.end(), [this](const auto& p) { return p.t >= now; });
      double err = std::hypot(it->x - state.x, it->y - state.y);
      if (it != traj.begin()) err = std::min(err, std::hypot((it - 1)->x - state.x, (it - 1)->y - state.y));
      maxTrackingError = std::max(maxTrackingError, err);
    }
    if (motionStart < 0.0 && state.v > 0.01) motionStart = now;
    const double c = loop_->clearance();
    minClearance = std::min(minClearance, c);
    if (c < 0.0 && ++collisions == 1) {
      ADD_FAILURE() << "collision at t=" << now - kT0 << " (" << state.x << ", " << state.y
                    << ") v=" << state.v << " penetration " << -c;
    }
    if (loop_->refusals() > refusals_) {
      refusals_ = loop_->refusals();
      ADD_FAILURE() << "the controller refused a trajectory: " << loop_->lastRefusal()
                    << " at t=" << now - kT0;
    }
  }

  /// Steps until `done()` or `maxTime` simulated seconds; true when done.
  template <class Done>
  bool runUntil(Done done, double maxTime) {
    for (const double end = now + maxTime; now < end;) {
      step();
      if (done()) return true;
    }
    return false;
  }

  /// From now on the planner is told of the unknown obstacles (the test patched its map): published
  /// trajectories are checked against them too. Until then the planner cannot be blamed for crossing them.
  void revealUnknown() { known_ = &loop_->world(); }

  /// The last trajectory the executive published (absolute times).
  const core::Trajectory& lastTrajectory() const { return loop_->lastTrajectory(); }

  /// At rest (as the base's truth has it) in the goal region.
  bool atRestIn(const core::Goal& g) const {
    return std::abs(state.v) < 1e-3 && std::abs(state.omega) < 1e-3 && g.contains(state.x, state.y);
  }

  static constexpr double kT0 = closed_loop::ClosedLoop::kT0;
  double now = kT0;
  core::State state;
  double lowerBound = 0.0;
  double motionStart = -1.0;
  double minClearance = 1e9;
  double maxTrackingError = 0.0;
  int collisions = 0;
  int iterationsPerCycle = 300;
  std::string lastStatus;
  std::string cycleStatus;  // the status as the node publishes it: after the cycle, before growth
  // Published while the executive was not extending them, yet not ending at rest.
  int unfinishedIdlePlans = 0;

 private:
  void checkPublished(const core::Trajectory& traj) {
    const double t0 = loop_->now();
    for (const auto& p : traj.points) {
      const sim::World& known = known_ != nullptr ? *known_ : *knownWorld_;
      if (p.t >= t0 && known.clearance({p.x, p.y}, t0) < limits_.radius) {
        ADD_FAILURE() << "a published trajectory collides at t=" << p.t - kT0 << " (" << p.x << ", " << p.y
                      << ") now=" << t0 - kT0 << " phase " << planner::toString(exec().phase());
        break;
      }
    }
    const auto& last = traj.points.back();
    if (exec().phase() != planner::Phase::Executing && (last.v != 0.0 || last.omega != 0.0)) {
      ++unfinishedIdlePlans;
      ADD_FAILURE() << "a plan nobody extends ends moving (v=" << last.v << ", omega=" << last.omega
                    << ") in phase " << planner::toString(exec().phase()) << " at t=" << t0 - kT0 << ": "
                    << exec().status().reason;
    }
  }

  core::RobotLimits limits_;
  Expected<core::LoadedScenario> loaded_;
  std::unique_ptr<closed_loop::ClosedLoop> loop_;
  std::shared_ptr<core::DistanceField> field_;
  std::unique_ptr<sim::World> knownWorld_;  // the map alone: what the planner was told
  const sim::World* known_ = nullptr;
  int refusals_ = 0;
};

}  // namespace dtrrt::testing
