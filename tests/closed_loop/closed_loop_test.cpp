// The planner node's logic and the robot's onboard controller in one process, without DDS: the executive
// plans at the control cycle, the simulated robot tracks what it publishes, and the world is checked at every
// simulation step. This is the whole loop of the node set minus the transport.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "executive.hpp"
#include "onboard_controller.hpp"
#include "world.hpp"

namespace {

using namespace dtrrt;

struct LoopResult {
  bool reached = false;
  double travel = 0.0;
  double minClearance = 1e9;
  int collisions = 0;
  double maxTrackingError = 0.0;
  double lowerBound = 0.0;
  std::string lastStatus;
};

/// Runs the loop on simulated time: the planner gets a fixed iteration budget per cycle, so results do not
/// depend on the machine's speed.
LoopResult runLoop(const std::string& scenarioFile, const std::vector<sim::Shape>& unknown, double maxTime) {
  auto loaded = core::loadScenarioWithMap(scenarioFile);
  EXPECT_TRUE(loaded.ok()) << loaded.error();
  const auto& sc = loaded->scenario;
  core::RobotLimits limits;
  core::PlannerParams params;
  planner::Executive exec(limits, params, planner::ExecutiveParams{}, 7);
  EXPECT_EQ(exec.setMap(loaded->grid), "");
  auto field = std::make_shared<core::DistanceField>(loaded->grid);
  sim::World world(field, unknown);
  sim::OnboardController robot({limits, {}, 1.0, 1.0});
  core::State state{sc.start.x, sc.start.y, sc.start.theta, 0.0, 0.0};

  LoopResult out;
  out.lowerBound =
      eval::lowerBound(*field, {sc.start.x, sc.start.y}, sc.goal, limits.radius, limits.maxV, limits.maxAccel)
          .time;
  exec.setGoal(sc.goal, 1, 1000.0);
  const double dt = 0.01;
  double now = 1000.0;
  double motionStart = -1.0;
  int iterationsPerCycle = 300;
  core::Trajectory lastTraj;
  for (int tick = 0; now < 1000.0 + maxTime; ++tick, now += dt) {
    if (tick % 10 == 0) {
      int budget = iterationsPerCycle;
      const core::StopPredicate stop = [&budget] { return --budget < 0; };
      auto traj = exec.cycle(now, planner::RobotFeedback{state, now}, std::nullopt, stop);
      exec.improve(now, stop);
      if (traj) {
        for (const auto& p : traj->points) {
          if (p.t >= now && world.clearance({p.x, p.y}, now) < limits.radius) {
            ADD_FAILURE() << "a published trajectory collides at t=" << p.t - 1000.0 << " (" << p.x << ", "
                          << p.y << ") now=" << now - 1000.0 << " phase " << planner::toString(exec.phase());
            break;
          }
        }
        lastTraj = *traj;
        sim::TimedTrajectory timed{*traj, 0.0, static_cast<std::uint64_t>(tick)};
        const std::string err = robot.accept(timed, state, now);
        EXPECT_EQ(err, "") << "at t=" << now - 1000.0;
      }
      out.lastStatus = exec.status().reason;
    }
    if (!lastTraj.points.empty() && now <= lastTraj.points.back().t) {
      // Distance to the reference, judged against the two trajectory points around now.
      const auto it = std::find_if(lastTraj.points.begin(), lastTraj.points.end(),
                                   [now](const auto& p) { return p.t >= now; });
      double err = std::hypot(it->x - state.x, it->y - state.y);
      if (it != lastTraj.points.begin())
        err = std::min(err, std::hypot((it - 1)->x - state.x, (it - 1)->y - state.y));
      out.maxTrackingError = std::max(out.maxTrackingError, err);
    }
    const core::Velocity cmd = robot.update(state, now, dt);
    state = core::integrate(state, cmd, dt);
    if (motionStart < 0.0 && state.v > 0.01) motionStart = now;
    const double c = world.clearance({state.x, state.y}, now) - limits.radius;
    out.minClearance = std::min(out.minClearance, c);
    if (c < 0.0 && ++out.collisions == 1) {
      ADD_FAILURE() << "collision at t=" << now - 1000.0 << " (" << state.x << ", " << state.y
                    << ") v=" << state.v << " penetration " << -c;
    }
    if (sc.goal.contains(state.x, state.y)) {
      out.reached = true;
      out.travel = now - motionStart;
      break;
    }
  }
  return out;
}

std::string scenario(const std::string& name) {
  return std::string(DTRRT_SCENARIOS_DIR) + "/" + name;
}

TEST(ClosedLoop, OpenRoomReachesTheGoalNearTheLowerBound) {
  const LoopResult r = runLoop(scenario("open.scenario.yaml"), {}, 120.0);
  EXPECT_TRUE(r.reached) << r.lastStatus;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.maxTrackingError, 0.2) << "the robot strayed from the trajectory it was given";
  EXPECT_LE(r.travel, 1.5 * r.lowerBound) << "travel " << r.travel << " s, bound " << r.lowerBound << " s";
}

TEST(ClosedLoop, ObstaclesReachesTheGoal) {
  const LoopResult r = runLoop(scenario("obstacles.scenario.yaml"), {}, 150.0);
  EXPECT_TRUE(r.reached) << r.lastStatus;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.maxTrackingError, 0.2) << "the robot strayed from the trajectory it was given";
  EXPECT_LE(r.travel, 1.5 * r.lowerBound) << "travel " << r.travel << " s, bound " << r.lowerBound << " s";
}

TEST(ClosedLoop, NarrowDoorwayReachesTheGoal) {
  const LoopResult r = runLoop(scenario("narrow.scenario.yaml"), {}, 150.0);
  EXPECT_TRUE(r.reached) << r.lastStatus;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.maxTrackingError, 0.2) << "the robot strayed from the trajectory it was given";
  EXPECT_LE(r.travel, 1.5 * r.lowerBound) << "travel " << r.travel << " s, bound " << r.lowerBound << " s";
}

}  // namespace
