// Statistical tests on the three public scenarios: success over fixed seeds within an iteration budget (not
// wall time), with every first trajectory checked independently.
#include <gtest/gtest.h>

#include "dtrrt/core/dtrrt.hpp"
#include "dtrrt/core/scenario.hpp"
#include "tree_check.hpp"

using namespace dtrrt::core;

namespace {

constexpr int kSeeds = 50;
constexpr std::uint64_t kIterationBudget = 60000;

void runScenario(const std::string& name) {
  auto loaded = loadScenarioWithMap(std::string(DTRRT_SCENARIO_DIR) + "/" + name + ".scenario.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  auto robot = loadRobotLimits(std::string(DTRRT_SCENARIO_DIR) + "/robot.yaml");
  ASSERT_TRUE(robot.ok()) << robot.error();
  const auto field = std::make_shared<const DistanceField>(loaded->grid);
  const Scenario& s = loaded->scenario;
  const PlannerParams params;
  int solved = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    DtRrtPlanner planner(*robot, params, static_cast<std::uint64_t>(seed));
    planner.setMap(field);
    ASSERT_EQ(planner.setProblem({{s.start.x, s.start.y, s.start.theta, 0.0, 0.0}, s.goal}),
              PlanStatus::Accepted);
    const PlanResult r = planner.solve(nullptr, {kIterationBudget, true});
    if (r.status != PlanStatus::Solved) {
      ADD_FAILURE() << name << " seed " << seed << " not solved in " << kIterationBudget << " iterations";
      continue;
    }
    ++solved;
    ASSERT_EQ(dtrrt::test::checkTrajectory(r.trajectory, loaded->grid, *robot, params.controlCycle), "")
        << name << " seed " << seed;
    ASSERT_TRUE(s.goal.contains(r.trajectory.points.back().x, r.trajectory.points.back().y));
  }
  EXPECT_GE(solved * 100, kSeeds * 99) << name << ": " << solved << "/" << kSeeds;
}

}  // namespace

TEST(Scenarios, OpenSolvedForEverySeed) {
  runScenario("open");
}
TEST(Scenarios, ObstaclesSolvedForEverySeed) {
  runScenario("obstacles");
}
TEST(Scenarios, NarrowSolvedForEverySeed) {
  runScenario("narrow");
}

TEST(Scenarios, TreesStayValidOnARealMap) {
  auto loaded = loadScenarioWithMap(std::string(DTRRT_SCENARIO_DIR) + "/obstacles.scenario.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.error();
  const RobotLimits robot;
  const PlannerParams params;
  DtRrtPlanner planner(robot, params, 99);
  ASSERT_TRUE(planner.setMap(loaded->grid).ok());
  const Scenario& s = loaded->scenario;
  ASSERT_EQ(planner.setProblem({{s.start.x, s.start.y, s.start.theta, 0.0, 0.0}, s.goal}),
            PlanStatus::Accepted);
  const PlanResult r = planner.solve(nullptr, {1500, false});
  EXPECT_EQ(r.status, PlanStatus::Solved);
  dtrrt::test::TreeCheckOptions o;
  o.extendRadius = params.extendRadius;
  EXPECT_EQ(dtrrt::test::checkTree(planner.treeView(), loaded->grid, robot, params.controlCycle, o), "");
}
