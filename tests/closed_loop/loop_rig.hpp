// The planner node's logic and the robot's onboard controller in one loop on simulated time, without DDS:
// the executive plans at the control cycle with a fixed iteration budget (results do not depend on the
// machine's speed), the simulated robot tracks what it publishes, and the world is checked at every step.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "executive.hpp"
#include "onboard_controller.hpp"
#include "world.hpp"

namespace dtrrt::testing {

class LoopRig {
 public:
  LoopRig(const std::string& scenarioFile, const std::vector<sim::Shape>& unknown,
          planner::ExecutiveParams execParams = {})
      : loaded_(core::loadScenarioWithMap(scenarioFile)),
        exec_(limits_, core::PlannerParams{}, execParams, 7),
        robot_({limits_, {}, 1.0, 1.0}) {
    EXPECT_TRUE(loaded_.ok()) << loaded_.error();
    const auto& sc = loaded_->scenario;
    EXPECT_TRUE(exec_.setMap(loaded_->grid).ok());
    field_ = std::make_shared<core::DistanceField>(loaded_->grid);
    world_ = std::make_unique<sim::World>(field_, unknown);
    knownWorld_ = std::make_unique<sim::World>(field_, std::vector<sim::Shape>{});
    state = {sc.start.x, sc.start.y, sc.start.theta, 0.0, 0.0};
    lowerBound = eval::lowerBound(*field_, {sc.start.x, sc.start.y}, sc.goal, limits_.radius, limits_.maxV,
                                  limits_.maxAccel)
                     .time;
  }

  const core::Scenario& scenario() const { return loaded_->scenario; }
  const core::OccupancyGrid& grid() const { return loaded_->grid; }
  planner::Executive& exec() { return exec_; }
  const core::RobotLimits& limits() const { return limits_; }

  /// One 10 ms simulation step; every tenth step is a planner cycle.
  void step() {
    if (tick_ % 10 == 0) plannerCycle();
    ++tick_;
    if (!lastTraj_.points.empty() && now <= lastTraj_.points.back().t) {
      const auto it = std::find_if(lastTraj_.points.begin(), lastTraj_.points.end(),
                                   [this](const auto& p) { return p.t >= now; });
      double err = std::hypot(it->x - state.x, it->y - state.y);
      if (it != lastTraj_.points.begin())
        err = std::min(err, std::hypot((it - 1)->x - state.x, (it - 1)->y - state.y));
      maxTrackingError = std::max(maxTrackingError, err);
    }
    const core::Velocity cmd = robot_.update(state, now, kDt);
    state = core::integrate(state, cmd, kDt);
    now += kDt;
    if (motionStart < 0.0 && state.v > 0.01) motionStart = now;
    const double c = world_->clearance({state.x, state.y}, now) - limits_.radius;
    minClearance = std::min(minClearance, c);
    if (c < 0.0 && ++collisions == 1) {
      ADD_FAILURE() << "collision at t=" << now - kT0 << " (" << state.x << ", " << state.y
                    << ") v=" << state.v << " penetration " << -c;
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
  void revealUnknown() { known_ = world_.get(); }

  /// The last trajectory the executive published (absolute times).
  const core::Trajectory& lastTrajectory() const { return lastTraj_; }

  bool atRestIn(const core::Goal& g) const {
    return state.v == 0.0 && state.omega == 0.0 && g.contains(state.x, state.y);
  }

  static constexpr double kT0 = 1000.0;
  static constexpr double kDt = 0.01;
  double now = kT0;
  core::State state;
  double lowerBound = 0.0;
  double motionStart = -1.0;
  double minClearance = 1e9;
  double maxTrackingError = 0.0;
  int collisions = 0;
  int iterationsPerCycle = 300;
  std::optional<planner::PoseEstimate> pose;  // handed to every planner cycle when set
  std::string lastStatus;
  std::string cycleStatus;  // the status as the node publishes it: after the cycle, before growth
  // Published while the executive was not extending them, yet not ending at rest.
  int unfinishedIdlePlans = 0;

 private:
  void plannerCycle() {
    int budget = iterationsPerCycle;
    const core::StopPredicate stop = [&budget] { return --budget < 0; };
    auto traj = exec_.cycle(now, planner::RobotFeedback{state, now}, pose, stop);
    cycleStatus = exec_.status().reason;
    exec_.improve(now, stop);
    lastStatus = exec_.status().reason;
    if (!traj) return;
    for (const auto& p : traj->points) {
      const sim::World& known = known_ != nullptr ? *known_ : *knownWorld_;
      if (p.t >= now && known.clearance({p.x, p.y}, now) < limits_.radius) {
        ADD_FAILURE() << "a published trajectory collides at t=" << p.t - kT0 << " (" << p.x << ", " << p.y
                      << ") now=" << now - kT0 << " phase " << planner::toString(exec_.phase());
        break;
      }
    }
    const auto& last = traj->points.back();
    if (exec_.phase() != planner::Phase::Executing && (last.v != 0.0 || last.omega != 0.0)) {
      ++unfinishedIdlePlans;
      ADD_FAILURE() << "a plan nobody extends ends moving (v=" << last.v << ", omega=" << last.omega
                    << ") in phase " << planner::toString(exec_.phase()) << " at t=" << now - kT0 << ": "
                    << lastStatus;
    }
    lastTraj_ = *traj;
    // As on the wire: stamped when sent, points relative to the stamp (the robot checks the clocks with it).
    sim::TimedTrajectory timed{*traj, now, static_cast<std::uint64_t>(tick_)};
    for (auto& p : timed.trajectory.points) p.t -= now;
    const auto accepted = robot_.accept(timed, state, now);
    EXPECT_TRUE(accepted.ok()) << accepted.error() << " at t=" << now - kT0;
  }

  core::RobotLimits limits_;
  Expected<core::LoadedScenario> loaded_;
  planner::Executive exec_;
  std::shared_ptr<core::DistanceField> field_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::World> knownWorld_;  // the map alone: what the planner was told
  const sim::World* known_ = nullptr;
  sim::OnboardController robot_;
  core::Trajectory lastTraj_;
  long tick_ = 0;
};

}  // namespace dtrrt::testing
