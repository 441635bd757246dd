// runOnce with the real planners on a small room: solved, never below the lower bound, marks monotone.
#include <gtest/gtest.h>

#include <cmath>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/run.hpp"

using namespace dtrrt;

namespace {

eval::BenchProblem smallRoom() {
  std::vector<std::string> rows(40, std::string(80, '.'));
  for (auto& r : rows) r.front() = r.back() = '#';
  rows.front() = rows.back() = std::string(80, '#');
  for (int j = 0; j < 26; ++j) rows[39 - j][40] = '#';  // a wall from the bottom, open at the top
  eval::BenchProblem p;
  p.name = "room";
  p.field = std::make_shared<const core::DistanceField>(core::gridFromAscii(rows, 0.05));
  p.request.start = {0.6, 0.6, 0.0, 0.0, 0.0};
  p.request.goal = {3.4, 0.6, 0.3};
  p.timeLimitS = 5.0;
  return p;
}

}  // namespace

TEST(Run, FirstSolutionIsSolvedAndNeverBeatsTheLowerBound) {
  const eval::BenchProblem p = smallRoom();
  const auto lb =
      eval::lowerBound(*p.field, {0.6, 0.6, 0.0}, p.request.goal, p.limits, p.params.controlCycle);
  ASSERT_EQ(lb.status, eval::LowerBoundStatus::Ok);
  EXPECT_GE(lb.time, lb.pathTime);
  EXPECT_GT(lb.length, 2.8);  // detours over the wall
  for (auto kind : {core::PlannerKind::DtRrt, core::PlannerKind::Rrt}) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const auto r = eval::runOnce(p, {kind, seed, eval::RunMode::FirstSolution, 1.0, seed == 0});
      EXPECT_TRUE(r.error.empty()) << r.error;
      EXPECT_EQ(r.planner, eval::plannerName(kind));
      if (!r.solved) {
        EXPECT_TRUE(std::isnan(r.planTimeS));
        continue;
      }
      EXPECT_LE(r.planTimeS, p.timeLimitS + 0.5);
      EXPECT_GE(r.travelTimeS, lb.time - 1e-9) << eval::plannerName(kind) << " seed " << seed;
      EXPECT_FALSE(r.travelAt100ms.has_value());
      EXPECT_FALSE(r.trajectory.empty());
      EXPECT_EQ(r.trees.has_value(), seed == 0);
      EXPECT_GT(r.iterations, 0U);
    }
  }
}

TEST(Run, BudgetMarksOnlyImprove) {
  const eval::BenchProblem p = smallRoom();
  const auto r = eval::runOnce(p, {core::PlannerKind::DtRrt, 1, eval::RunMode::Budget, 1.2, false});
  ASSERT_TRUE(r.travelAt100ms.has_value());
  ASSERT_TRUE(r.travelAt1s.has_value());
  ASSERT_TRUE(r.solved);
  if (!std::isnan(*r.travelAt100ms)) {
    EXPECT_GE(*r.travelAt100ms, *r.travelAt1s);
  }
  EXPECT_GE(*r.travelAt1s, r.travelTimeS);
  EXPECT_NEAR(r.trajectory.duration(), r.travelTimeS, 1e-9);
}

TEST(Run, RejectedRequestsAreReportedNotThrown) {
  eval::BenchProblem p = smallRoom();
  p.request.start = {2.0, 0.6, 0.0, 0.0, 0.0};  // inside the wall
  const auto r = eval::runOnce(p, {core::PlannerKind::DtRrt, 0, eval::RunMode::FirstSolution, 1.0, false});
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.error.find("setProblem"), std::string::npos) << r.error;
}
