// The travel-time lower bound: exact answers on small grids, and properties on random grids; the
// heading-aware bound: closed forms, brute-forced feasible trajectories and the planner's own trajectories
// never beat it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <queue>
#include <random>

#include "dtrrt/core/distance_field.hpp"
#include "dtrrt/core/dtrrt.hpp"
#include "dtrrt/core/dynamics.hpp"
#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/lower_bound.hpp"

using namespace dtrrt;
using core::Point2;

namespace {

std::vector<std::string> emptyRoom(int w, int h) {
  std::vector<std::string> rows(h, std::string(w, '.'));
  return rows;
}

// Clearance = centre distance - res*sqrt(2), so with res 0.1 and radius 0.01 exactly the cells within
// Chebyshev distance 1 of an obstacle cell are blocked for the robot.
constexpr double kRes = 0.1;
constexpr double kSmallRobot = 0.01;

}  // namespace

TEST(LowerBound, StraightLineEndsOnTheGoalCircle) {
  const core::DistanceField field(core::gridFromAscii(emptyRoom(30, 12), kRes));
  const auto lb = eval::lowerBound(field, {0.25, 0.6}, {2.75, 0.6, 0.3}, kSmallRobot, 1.0, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
  EXPECT_NEAR(lb.length, 2.2, 1e-9);
  EXPECT_NEAR(lb.time, 2.2 / 1.0 + 1.0 / (2 * 0.6), 1e-9);
  ASSERT_EQ(lb.path.size(), 2U);
  EXPECT_NEAR(lb.path.back().x, 2.45, 1e-9);
  EXPECT_NEAR(eval::pathLength(lb.path), lb.length, 1e-9);
}

TEST(LowerBound, BendsAroundTheInflatedCornersOfAWall) {
  auto rows = emptyRoom(40, 20);
  for (int j = 0; j < 12; ++j) rows[19 - j][19] = rows[19 - j][20] = '#';  // wall x in [1.9, 2.1), y < 1.2
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  // Blocked for the robot: x in [1.8, 2.2), y < 1.3; the path wraps the corners (1.8, 1.3) and (2.2, 1.3).
  const auto lb = eval::lowerBound(field, {0.5, 0.3}, {3.5, 0.3, 0.2}, kSmallRobot, 1.0, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
  const double expected = 2.0 * std::hypot(1.3, 1.0) + 0.4 - 0.2;
  EXPECT_NEAR(lb.length, expected, 1e-9);
  ASSERT_EQ(lb.path.size(), 4U);
  EXPECT_NEAR(lb.path[1].x, 1.8, 1e-9);
  EXPECT_NEAR(lb.path[1].y, 1.3, 1e-9);
  EXPECT_NEAR(lb.path[2].x, 2.2, 1e-9);
  EXPECT_GT(lb.length, 3.0 - 0.2);  // longer than the blocked straight line
}

TEST(LowerBound, StartInsideTheGoalDiscCostsNothing) {
  const core::DistanceField field(core::gridFromAscii(emptyRoom(10, 10), kRes));
  const auto lb = eval::lowerBound(field, {0.5, 0.5}, {0.6, 0.5, 0.3}, kSmallRobot, 1.0, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok);
  EXPECT_EQ(lb.length, 0.0);
  EXPECT_EQ(lb.time, 0.0);
}

TEST(LowerBound, ReportsUnreachableBlockedAndInvalidInputs) {
  auto rows = emptyRoom(30, 10);
  for (auto& r : rows) r[15] = '#';  // a full wall
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  EXPECT_EQ(eval::lowerBound(field, {0.5, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::GoalUnreachable);
  EXPECT_EQ(eval::lowerBound(field, {1.55, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::StartBlocked);
  EXPECT_EQ(eval::lowerBound(field, {-1.0, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::StartBlocked);
  EXPECT_EQ(eval::lowerBound(field, {NAN, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::InvalidInput);
  EXPECT_EQ(eval::lowerBound(field, {0.5, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 0, 0.6).status,
            eval::LowerBoundStatus::InvalidInput);
  EXPECT_EQ(eval::lowerBound(core::DistanceField{}, {0.5, 0.5}, {2.5, 0.5, 0.2}, kSmallRobot, 1, 0.6).status,
            eval::LowerBoundStatus::InvalidInput);
}

TEST(LowerBound, GoalReachableOnlyThroughAGapInTheDisc) {
  // The goal centre sits inside an obstacle; only the disc's left part is free.
  auto rows = emptyRoom(40, 10);
  for (int j = 0; j < 10; ++j) {
    for (int i = 30; i < 40; ++i) rows[j][i] = '#';
  }
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  const auto lb = eval::lowerBound(field, {0.5, 0.5}, {3.1, 0.5, 0.5}, kSmallRobot, 1, 0.6);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
  EXPECT_GT(lb.length, 2.0);   // the disc starts at x = 2.6; the robot can go up to x < 2.9
  EXPECT_LT(lb.length, 2.15);  // first free cell centre inside the disc: x = 2.65
}

TEST(LowerBound, SegmentFreeRefusesDiagonalSqueezesAndAllowsWallEdges) {
  auto rows = emptyRoom(14, 14);
  rows[13 - 5][5] = '#';  // blocked for the robot: cells [4, 6]^2
  rows[13 - 8][8] = '#';  // and [7, 9]^2, touching the first block at grid point (7, 7)
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  EXPECT_TRUE(eval::segmentFree(field, {0.15, 0.15}, {1.25, 0.15}, kSmallRobot));
  EXPECT_FALSE(eval::segmentFree(field, {0.75, 0.65}, {0.65, 0.75}, kSmallRobot));  // through (7, 7)
  EXPECT_TRUE(eval::segmentFree(field, {0.4, 0.4}, {0.4, 0.7}, kSmallRobot));       // along the block's edge
  EXPECT_FALSE(eval::segmentFree(field, {0.5, 0.4}, {0.5, 0.7}, kSmallRobot));      // through the block
  EXPECT_FALSE(eval::segmentFree(field, {0.15, 0.15}, {1.55, 0.15}, kSmallRobot));  // leaves the map
}

TEST(LowerBound, MinTravelTimeIsExactForShortPaths) {
  EXPECT_NEAR(eval::minTravelTime(10.0, 1.0, 0.5), 11.0, 1e-12);
  EXPECT_NEAR(eval::minTravelTime(0.25, 1.0, 0.5), 1.0, 1e-12);  // sqrt(2 * 0.25 / 0.5)
  EXPECT_EQ(eval::minTravelTime(0.0, 1.0, 0.5), 0.0);
}

namespace {

// 8-connected Dijkstra over free cell centres (no corner cutting), from the start cell to the first cell
// centre inside the goal disc: a feasible path, so never shorter than the bound.
double gridPathLength(const core::DistanceField& f, Point2 s, const core::Goal& goal, double r) {
  const auto& g = f.grid();
  auto isFree = [&](int i, int j) {
    if (!g.inBounds(i, j)) return false;
    const Point2 c = g.cellCenter(i, j);
    return f.clearance(c.x, c.y) > r;
  };
  std::vector<double> d(static_cast<std::size_t>(g.width) * g.height, INFINITY);
  using E = std::pair<double, int>;
  std::priority_queue<E, std::vector<E>, std::greater<>> q;
  int si = 0, sj = 0;
  g.worldToCell(s.x, s.y, si, sj);
  const Point2 c0 = g.cellCenter(si, sj);
  d[sj * g.width + si] = std::hypot(c0.x - s.x, c0.y - s.y);
  q.push({d[sj * g.width + si], sj * g.width + si});
  while (!q.empty()) {
    auto [du, u] = q.top();
    q.pop();
    if (du > d[u]) continue;
    const int i = u % g.width, j = u / g.width;
    if (goal.contains(g.cellCenter(i, j).x, g.cellCenter(i, j).y)) return du;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || !isFree(i + di, j + dj) || !isFree(i + di, j) || !isFree(i, j + dj))
          continue;
        const int v = (j + dj) * g.width + i + di;
        const double nd = du + std::hypot(di, dj) * g.resolution;
        if (nd < d[v]) d[v] = nd, q.push({nd, v});
      }
    }
  }
  return INFINITY;
}

}  // namespace

TEST(LowerBound, RandomGridsBoundFeasiblePathsAndStayFree) {
  std::mt19937 rng(7);
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto rows = emptyRoom(40, 30);
    std::uniform_int_distribution<int> x(0, 39), y(0, 29), size(1, 5);
    for (int k = 0; k < 12; ++k) {
      const int i0 = x(rng), j0 = y(rng), w = size(rng), h = size(rng);
      for (int j = j0; j < std::min(30, j0 + h); ++j) {
        for (int i = i0; i < std::min(40, i0 + w); ++i) rows[j][i] = '#';
      }
    }
    const core::DistanceField field(core::gridFromAscii(rows, kRes));
    const Point2 s{0.25 + 0.1 * (trial % 3), 0.35};
    const core::Goal goal{3.6, 2.6, 0.25};
    const auto lb = eval::lowerBound(field, s, goal, kSmallRobot, 1.0, 0.6);
    const double grid = gridPathLength(field, s, goal, kSmallRobot);
    if (lb.status != eval::LowerBoundStatus::Ok) {
      if (lb.status == eval::LowerBoundStatus::GoalUnreachable) {
        EXPECT_TRUE(std::isinf(grid)) << trial;
      }
      continue;
    }
    ++compared;
    EXPECT_LE(lb.length, grid + 1e-9) << trial;
    EXPECT_GE(lb.length, std::hypot(goal.x - s.x, goal.y - s.y) - goal.radius - 1e-9) << trial;
    EXPECT_NEAR(eval::pathLength(lb.path), lb.length, 1e-9) << trial;
    for (std::size_t k = 1; k < lb.path.size(); ++k) {
      EXPECT_TRUE(eval::segmentFree(field, lb.path[k - 1], lb.path[k], kSmallRobot)) << trial << " seg " << k;
    }
    EXPECT_LE(std::hypot(lb.path.back().x - goal.x, lb.path.back().y - goal.y), goal.radius + 1e-9);
  }
  EXPECT_GT(compared, 10);
}

// ---------------------------------------------------------------------------------------------------------
// The heading-aware bound.

namespace {

constexpr double kCycle = 0.1;  // the planner's control cycle

core::RobotLimits smallPaperRobot() {
  core::RobotLimits l;  // the defaults are the paper's robot: v 1, a 0.6, w 30 deg/s, alpha 30 deg/s^2
  l.radius = kSmallRobot;
  return l;
}

/// A trajectory of `policy` (desired velocities each cycle, limited by core::stepDynamics as the planner's
/// edges are): the time of its first cycle point inside the goal (how the planner measures travel), or inf
/// when it does not arrive by tMax or a cycle point fails `pointOk`. `points` gets the cycle points.
using Policy = std::function<core::Velocity(const core::State&, int cycle)>;
double arrivalTime(core::State s, const core::Goal& goal, const core::RobotLimits& limits, double dt,
                   const Policy& policy, double tMax, const std::function<bool(Point2)>& pointOk,
                   std::vector<Point2>& points) {
  points.assign(1, {s.x, s.y});
  for (int k = 1; k * dt <= tMax; ++k) {
    s = core::stepDynamics(s, policy(s, k), limits, dt);
    points.push_back({s.x, s.y});
    if (!pointOk(points.back())) return INFINITY;
    if (goal.contains(s.x, s.y)) return k * dt;
  }
  return INFINITY;
}

/// Bang-bang on the heading error toward `bearing`: the largest turn rate from which the robot can still
/// stop turning at the bearing (omega^2 / (2 alpha) <= |error|).
double steerToward(const core::State& s, double bearing, const core::RobotLimits& l) {
  const double err = core::wrapAngle(bearing - s.theta);
  const double w = std::copysign(std::min(l.maxOmega, std::sqrt(2.0 * l.maxAlpha * std::abs(err))), err);
  return std::abs(err) < 1e-3 ? 0.0 : w;
}

double bearingTo(const core::State& s, const core::Goal& g) {
  return std::atan2(g.y - s.y, g.x - s.x);
}

/// The policies the brute force tries from one start: random bang-bang and random piecewise-constant
/// accelerations, turn-in-place-then-drive, drive-while-turning toward the goal, and max-curvature arcs held
/// for a while before a straight run.
std::vector<Policy> policies(const core::Goal& goal, const core::RobotLimits& l, std::mt19937& rng) {
  std::vector<Policy> out;
  const double dt = kCycle;
  out.push_back([&goal, &l](const core::State& s, int) {  // turn on the spot, then drive
    const double err = std::abs(core::wrapAngle(bearingTo(s, goal) - s.theta));
    const bool aligned = err < 0.05 && std::abs(s.omega) < 0.05;
    return core::Velocity{aligned || s.v > 0.0 ? l.maxV : 0.0, steerToward(s, bearingTo(s, goal), l)};
  });
  for (double slow : {1.0, 0.6, 0.3}) {  // drive while turning, at full or reduced speed until aligned
    out.push_back([&goal, &l, slow](const core::State& s, int) {
      const double err = std::abs(core::wrapAngle(bearingTo(s, goal) - s.theta));
      return core::Velocity{err > 0.5 ? slow * l.maxV : l.maxV, steerToward(s, bearingTo(s, goal), l)};
    });
  }
  std::uniform_real_distribution<double> arcTime(0.0, 8.0);
  for (int k = 0; k < 6; ++k) {  // a max-curvature arc either way, then steer to the goal
    const double sign = k % 2 == 0 ? 1.0 : -1.0, until = arcTime(rng);
    out.push_back([&goal, &l, sign, until, dt](const core::State& s, int cycle) {
      if (cycle * dt <= until) return core::Velocity{l.maxV, sign * l.maxOmega};
      return core::Velocity{l.maxV, steerToward(s, bearingTo(s, goal), l)};
    });
  }
  std::uniform_int_distribution<int> hold(1, 15), pick(0, 2);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 12; ++k) {  // random accelerations, bang-bang (even k) or any (odd k), held 1-15 cycles
    auto plan = std::make_shared<std::vector<std::pair<double, double>>>();
    while (plan->size() < 400) {
      const double dv = k % 2 == 0 ? (pick(rng) - 0.5) * 2.0 : unit(rng);  // biased toward speeding up
      const double dw = k % 2 == 0 ? pick(rng) - 1.0 : unit(rng);
      plan->insert(plan->end(), hold(rng), {std::clamp(dv, -1.0, 1.0) * l.maxAccel, dw * l.maxAlpha});
    }
    out.push_back([plan, dt](const core::State& s, int cycle) {
      const auto [av, aw] = (*plan)[std::min<std::size_t>(cycle - 1, plan->size() - 1)];
      return core::Velocity{s.v + av * dt, s.omega + aw * dt};
    });
  }
  return out;
}

}  // namespace

TEST(HeadingBound, GoalStraightAheadIsTheStraightDrive) {
  // Nothing to turn: the heading bound is the straight drive from rest, minTravelTime(D - R), in both the
  // cruising and the accelerating regime, and so is the path bound.
  const core::DistanceField field(core::gridFromAscii(emptyRoom(60, 20), kRes));
  const core::RobotLimits l = smallPaperRobot();
  for (double goalX : {5.0, 1.0}) {
    const core::Goal goal{goalX, 1.0, 0.4};
    const double expected = eval::minTravelTime(goalX - 0.5 - 0.4, 1.0, 0.6);
    for (double cycle : {0.0, kCycle}) {
      const auto lb = eval::lowerBound(field, {0.5, 1.0, 0.0}, goal, l, cycle);
      ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
      EXPECT_NEAR(lb.headingTime, expected, 1e-12) << goalX;
      EXPECT_NEAR(lb.pathTime, expected, 1e-12) << goalX;
      EXPECT_EQ(lb.time, std::max(lb.pathTime, lb.headingTime));
      EXPECT_NEAR(lb.time, expected, 1e-12);
    }
  }
  EXPECT_NEAR(eval::minTravelTime(5.0 - 0.9, 1.0, 0.6), 4.1 + 1.0 / 1.2, 1e-12);  // by hand
  EXPECT_NEAR(eval::minTravelTime(1.0 - 0.9, 1.0, 0.6), std::sqrt(2.0 * 0.1 / 0.6), 1e-12);
}

TEST(HeadingBound, GoalStraightBehindMatchesTheClosedForm) {
  // Paper limits: w = alpha = pi/6, so t_w = 1 s and Phi(1) = pi/12; v_max is reached at 5/3 s. Toward the
  // goal (beta = pi) the rate bound is 0 until Phi = pi/2, at t_z = 1 + (pi/2 - pi/12) / (pi/6) = 3.5 s
  // (speed already v_max = 1); then it is cos(pi - Phi) = sin(w (t - t_z)) until Phi = pi at 6.5 s, a
  // progress of (1 - cos(w (t - t_z))) / w that reaches 1 / w = 6 / pi m at 6.5 s; then it is 1 m/s. Other
  // directions give less (they trade a shorter turn for a shorter distance at second order), so:
  //   D <= 6/pi: T = 3.5 + (6/pi) acos(1 - pi D / 6);   D > 6/pi: T = 6.5 + D - 6/pi.
  const core::RobotLimits l = smallPaperRobot();
  const double w = core::kPi / 6.0;
  ASSERT_NEAR(l.maxOmega, w, 1e-15);
  ASSERT_NEAR(l.maxAlpha, w, 1e-15);
  const auto closedForm = [w](double d) {
    return d <= 1.0 / w ? 3.5 + std::acos(1.0 - w * d) / w : 6.5 + d - 1.0 / w;
  };
  EXPECT_NEAR(closedForm(3.5), 10.0 - 6.0 / core::kPi, 1e-12);  // 8.0901406829 s
  const core::DistanceField field(core::gridFromAscii(emptyRoom(120, 20), kRes));
  for (double d : {3.5, 1.0, 6.0 / core::kPi, 0.3}) {
    const core::Pose2 start{5.0, 1.0, core::kPi};  // facing -x; the goal is at +x
    const core::Goal goal{5.0 + d + 0.5, 1.0, 0.5};
    EXPECT_NEAR(eval::headingProgressTime(core::kPi, d, l), closedForm(d), 1e-9) << d;
    EXPECT_NEAR(eval::headingTravelTime(start, goal, l), closedForm(d), 1e-9) << d;
    EXPECT_NEAR(eval::headingTravelTime(start, goal, l, kCycle), closedForm(d), 1e-9) << d;
    const auto lb = eval::lowerBound(field, start, goal, l, kCycle);
    ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << lb.message;
    EXPECT_NEAR(lb.time, closedForm(d), 1e-9) << d;
    EXPECT_NEAR(lb.pathTime, eval::minTravelTime(d, 1.0, 0.6), 1e-12) << d;
  }
}

TEST(HeadingBound, OneDirectionMatchesAnIndependentIntegration) {
  // headingProgressTime against a plain fine midpoint sum of the rate formula (no pieces, no closed forms),
  // for the paper's robot (the turn rate saturates first) and for one whose speed saturates first (chords).
  core::RobotLimits fastSpeed = smallPaperRobot();
  fastSpeed.maxAccel = 3.0;
  for (const core::RobotLimits& l : {smallPaperRobot(), fastSpeed}) {
    const auto rate = [&l](double beta, double t) {
      const double tw = l.maxOmega / l.maxAlpha;
      const double phi = t <= tw ? 0.5 * l.maxAlpha * t * t : 0.5 * l.maxOmega * tw + l.maxOmega * (t - tw);
      return std::min(l.maxV, l.maxAccel * t) *
             std::max(0.0, std::cos(std::clamp(beta - phi, 0.0, core::kPi)));
    };
    for (double beta : {0.0, 0.4, 1.2, 2.0, 2.8, core::kPi}) {
      for (double d : {0.05, 0.7, 2.5, 9.0}) {
        double progress = 0.0, t = 0.0;
        const double h = 5e-5;
        while (progress + h * rate(beta, t + 0.5 * h) < d) progress += h * rate(beta, t + 0.5 * h), t += h;
        const double numeric = t + (d - progress) / rate(beta, t + 0.5 * h);
        EXPECT_NEAR(eval::headingProgressTime(beta, d, l), numeric, 1e-6) << beta << " " << d;
      }
    }
  }
}

TEST(HeadingBound, CycleBoundNeverExceedsTheContinuousOne) {
  const core::RobotLimits l = smallPaperRobot();
  for (double beta = 0.0; beta <= core::kPi; beta += 0.05) {
    double previous = 0.0;
    for (double d = 0.0; d < 8.0; d += 0.37) {
      const double continuous = eval::headingProgressTime(beta, d, l);
      const double cycle = eval::headingProgressTime(beta, d, l, kCycle);
      EXPECT_LE(cycle, continuous) << beta << " " << d;
      EXPECT_GT(cycle, continuous - 0.01) << beta << " " << d;  // the cycle model gains little
      EXPECT_GE(continuous, previous);                          // farther takes longer
      EXPECT_GE(continuous, eval::headingProgressTime(std::max(0.0, beta - 0.05), d, l));  // more turning too
      previous = continuous;
    }
  }
  EXPECT_TRUE(std::isnan(eval::headingProgressTime(1.0, 1.0, l, -0.1)));
  core::RobotLimits bad = l;
  bad.maxAlpha = 0.0;
  EXPECT_TRUE(std::isnan(eval::headingTravelTime({}, {3, 0, 0.5}, bad)));
  const core::DistanceField field(core::gridFromAscii(emptyRoom(30, 10), kRes));
  EXPECT_EQ(eval::lowerBound(field, {0.5, 0.5, NAN}, {2.5, 0.5, 0.2}, l).status,
            eval::LowerBoundStatus::InvalidInput);
}

// Brute force: many feasible trajectories from random starts and headings toward random goals, open room
// and random obstacle boxes; none may arrive before the bound. The trajectories are built exactly as the
// planner's (core::stepDynamics at 0.1 s, arrival = first cycle point in the disc), and the bound asked for
// is the one that covers that cycle model (controlCycle = 0.1: see headingProgressTime), so the only
// tolerance is rounding (1e-9 s): no allowance for the arcs of the mean velocities is needed.
TEST(HeadingBound, NoBruteForcedTrajectoryArrivesEarlier) {
  std::mt19937 rng(12);
  const core::RobotLimits l = smallPaperRobot();
  double closest = INFINITY;  // smallest arrival - bound seen: the brute force must come near the bound
  int arrivals = 0, obstacleArrivals = 0, headingWins = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const bool obstacles = trial % 3 == 2;
    auto rows = emptyRoom(80, 60);
    std::uniform_int_distribution<int> bx(0, 79), by(0, 59), size(2, 8);
    if (obstacles) {
      for (int k = 0; k < 10; ++k) {
        const int i0 = bx(rng), j0 = by(rng), w = size(rng), h = size(rng);
        for (int j = j0; j < std::min(60, j0 + h); ++j) {
          for (int i = i0; i < std::min(80, i0 + w); ++i) rows[j][i] = '#';
        }
      }
    }
    const core::DistanceField field(core::gridFromAscii(rows, kRes));
    std::uniform_real_distribution<double> x(1.0, 7.0), y(1.0, 5.0), angle(-core::kPi, core::kPi),
        radius(0.2, 0.6);
    const core::Pose2 start{x(rng), y(rng), angle(rng)};
    // Goals within reach of the policies, often behind or beside the start heading.
    const double dist = std::uniform_real_distribution<double>(0.5, 4.0)(rng), dir = angle(rng);
    const core::Goal goal{std::clamp(start.x + dist * std::cos(dir), 0.3, 7.7),
                          std::clamp(start.y + dist * std::sin(dir), 0.3, 5.7), radius(rng)};
    const auto lb = eval::lowerBound(field, start, goal, l, kCycle);
    if (lb.status != eval::LowerBoundStatus::Ok) continue;
    ASSERT_TRUE(std::isfinite(lb.time));
    headingWins += lb.headingTime > lb.pathTime ? 1 : 0;
    // Collision: every segment between cycle points must stay in the bound's free set (then the polyline is
    // a free path, no shorter than the bound's path): the cell of each point while simulating, every segment
    // exactly once a trajectory arrives.
    std::vector<char> freeCell(static_cast<std::size_t>(80) * 60);
    for (int j = 0; j < 60; ++j) {
      for (int i = 0; i < 80; ++i) {
        const Point2 c = field.grid().cellCenter(i, j);
        freeCell[static_cast<std::size_t>(j) * 80 + i] = field.clearance(c.x, c.y) > l.radius;
      }
    }
    const auto pointOk = [&](Point2 p) {
      int i = 0, j = 0;
      field.grid().worldToCell(p.x, p.y, i, j);
      return field.grid().inBounds(i, j) && freeCell[static_cast<std::size_t>(j) * 80 + i] != 0;
    };
    std::vector<Point2> points;
    for (const Policy& policy : policies(goal, l, rng)) {
      const core::State s0{start.x, start.y, start.theta, 0.0, 0.0};
      const double t = arrivalTime(s0, goal, l, kCycle, policy, lb.time + 12.0, pointOk, points);
      if (!std::isfinite(t)) continue;
      bool free = true;
      for (std::size_t k = 1; obstacles && free && k < points.size(); ++k) {
        free = eval::segmentFree(field, points[k - 1], points[k], l.radius);
      }
      if (!free) continue;
      ++arrivals;
      obstacleArrivals += obstacles ? 1 : 0;
      EXPECT_GE(t, lb.time - 1e-9) << "trial " << trial << " start (" << start.x << ", " << start.y << ", "
                                   << start.theta << ") goal (" << goal.x << ", " << goal.y << ", "
                                   << goal.radius << ") path " << lb.pathTime << " heading "
                                   << lb.headingTime;
      closest = std::min(closest, t - lb.time);
    }
  }
  std::printf("arrivals %d (%d among obstacles), heading bound larger in %d, closest %.4f s\n", arrivals,
              obstacleArrivals, headingWins, closest);
  EXPECT_GT(arrivals, 300);
  EXPECT_GT(obstacleArrivals, 50);
  EXPECT_GT(headingWins, 50);  // most goals are off the start heading
  EXPECT_LT(closest, 0.3);     // the brute force probes close to the bound
}

namespace {

std::string scenarioDir() {
  return DTRRT_SCENARIOS_DIR;
}

}  // namespace

// The planner's best trajectories on the public scenarios, with the start heading turned to 0, pi/2 and pi:
// none beats the combined bound.
TEST(HeadingBound, PlannerTrajectoriesOnThePublicScenariosNeverBeatIt) {
  const auto limits = core::loadRobotLimits(scenarioDir() + "/robot.yaml");
  ASSERT_TRUE(limits.ok()) << limits.error();
  const auto params = core::loadPlannerParams(scenarioDir() + "/robot.yaml");
  ASSERT_TRUE(params.ok()) << params.error();
  double closest = INFINITY;
  for (const char* name : {"open", "obstacles", "narrow"}) {
    const auto loaded = core::loadScenarioWithMap(scenarioDir() + "/" + name + ".scenario.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const core::Scenario& sc = loaded->scenario;
    const auto field = std::make_shared<const core::DistanceField>(loaded->grid);
    for (double theta : {0.0, 0.5 * core::kPi, core::kPi}) {
      const core::Pose2 start{sc.start.x, sc.start.y, theta};
      const auto lb = eval::lowerBound(*field, start, sc.goal, *limits, params->controlCycle);
      ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok) << name << ": " << lb.message;
      int solved = 0;
      for (std::uint64_t seed = 0; seed < 20; ++seed) {
        core::DtRrtPlanner planner(*limits, *params, seed);
        planner.setMap(field);
        ASSERT_EQ(planner.setProblem({{start.x, start.y, theta, 0.0, 0.0}, sc.goal}),
                  core::PlanStatus::Accepted);
        // The first solution, then a little refinement of it (the best trajectory only gets faster).
        const auto never = [] { return false; };
        const core::PlanResult first =
            planner.solve(never, {.maxIterations = 600, .stopAtFirstSolution = true});
        if (first.status != core::PlanStatus::Solved) continue;
        ++solved;
        const core::PlanResult refined = planner.solve(never, {.maxIterations = 30});
        for (const core::PlanResult& r : {first, refined}) {
          ASSERT_EQ(r.status, core::PlanStatus::Solved);
          EXPECT_NEAR(r.travelTime, r.trajectory.duration(), 1e-9);
          EXPECT_GE(r.travelTime, lb.time - 1e-9) << name << " theta " << theta << " seed " << seed;
          closest = std::min(closest, r.travelTime / lb.time);
        }
      }
      EXPECT_GE(solved, 5) << name << " theta " << theta;
    }
  }
  std::printf("closest planner travel / bound: %.3f\n", closest);
}

TEST(HeadingBound, NeverBelowThePathBoundAndAboveItForAGoalBehind) {
  std::mt19937 rng(5);
  const core::RobotLimits l = smallPaperRobot();
  auto rows = emptyRoom(60, 40);
  for (int j = 10; j < 30; ++j) rows[j][30] = '#';  // a wall in the middle
  const core::DistanceField field(core::gridFromAscii(rows, kRes));
  std::uniform_real_distribution<double> x(0.3, 5.7), y(0.3, 3.7), angle(-core::kPi, core::kPi);
  int compared = 0;
  for (int k = 0; k < 200; ++k) {
    const core::Pose2 start{x(rng), y(rng), angle(rng)};
    const core::Goal goal{x(rng), y(rng), 0.3};
    const auto lb = eval::lowerBound(field, start, goal, l, kCycle);
    const auto old = eval::lowerBound(field, {start.x, start.y}, goal, l.radius, l.maxV, l.maxAccel);
    ASSERT_EQ(lb.status, old.status);
    if (lb.status != eval::LowerBoundStatus::Ok) continue;
    ++compared;
    EXPECT_EQ(lb.pathTime, old.time);  // the path bound is unchanged
    EXPECT_EQ(old.pathTime, old.time);
    EXPECT_TRUE(std::isnan(old.headingTime));
    EXPECT_GE(lb.time, lb.pathTime);
    EXPECT_GE(lb.time, lb.headingTime);
  }
  EXPECT_GT(compared, 150);
  // Goal 3 m behind: the path bound ignores the half turn, the heading-aware one does not.
  const auto behind = eval::lowerBound(field, {2.5, 0.5, core::kPi}, {5.5, 0.5, 0.3}, l, kCycle);
  ASSERT_EQ(behind.status, eval::LowerBoundStatus::Ok);
  EXPECT_GT(behind.time, behind.pathTime + 3.0);
  EXPECT_NEAR(behind.time, 6.5 + 2.7 - 6.0 / core::kPi, 1e-9);
}
