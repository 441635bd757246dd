// Tables and CSV rows from hand-made run records.
#include <gtest/gtest.h>

#include <cmath>

#include "dtrrt/eval/report.hpp"

using namespace dtrrt::eval;

namespace {

RunRecord solvedRun(const char* planner, std::uint64_t seed, double plan, double travel) {
  RunRecord r;
  r.planner = planner;
  r.seed = seed;
  r.solved = true;
  r.planTimeS = plan;
  r.planCpuS = plan;
  r.travelTimeS = travel;
  r.iterations = 10 + seed;
  r.workspaceNodes = 5;
  r.stateNodes = 6;
  return r;
}

RunRecord unsolvedRun(const char* planner, std::uint64_t seed) {
  RunRecord r;
  r.planner = planner;
  r.seed = seed;
  return r;
}

}  // namespace

TEST(Report, CsvHeaderHasExactlyTheIssueColumns) {
  EXPECT_EQ(
      csvHeader(),
      "scenario,planner,seed,solved,plan_time_s,travel_time_s,travel_at_100ms_s,travel_at_1s_s,iterations,"
      "workspace_nodes,state_nodes");
}

TEST(Report, CsvRowsMarkNotApplicableEmptyAndUnsolvedNan) {
  EXPECT_EQ(csvRow("open", solvedRun("dtrrt", 3, 0.25, 14.5)), "open,dtrrt,3,1,0.25,14.5,,,13,5,6");
  RunRecord budget = unsolvedRun("rrt", 1);
  budget.travelAt100ms = RunRecord::kNaN;
  budget.travelAt1s = 20.0;
  EXPECT_EQ(csvRow("a,b", budget), "\"a,b\",rrt,1,0,nan,nan,nan,20,0,0,0");
}

TEST(Report, SummaryCountsOverTimeAndJudgesMediansOverAllRuns) {
  std::vector<RunRecord> runs = {solvedRun("rrt", 0, 1.0, 30.0), solvedRun("rrt", 1, 12.0, 40.0),
                                 unsolvedRun("rrt", 2)};
  const PlannerSummary s = summarizeRuns(runs, 10.0);
  EXPECT_EQ(s.planner, "rrt");
  EXPECT_EQ(s.runs, 3U);
  EXPECT_EQ(s.solved, 2U);
  EXPECT_EQ(s.overTime, 2U);  // unsolved + solved after the 10 s limit
  EXPECT_EQ(s.travel.count, 2U);
  EXPECT_DOUBLE_EQ(s.travel.median, 35.0);
  EXPECT_DOUBLE_EQ(s.medianTravelAll, 40.0);
  EXPECT_FALSE(s.travelAt100ms.has_value());
}

TEST(Report, TablesShowTheLowerBoundRatiosAndBothPlanners) {
  std::vector<RunRecord> dt, rrt;
  for (std::uint64_t k = 0; k < 4; ++k) {
    dt.push_back(solvedRun("dtrrt", k, 0.01, 13.0 + k));
    dt.back().travelAt100ms = 14.0 + k;
    dt.back().travelAt1s = 13.0 + k;
    rrt.push_back(solvedRun("rrt", k, 0.02, 26.0 + 2 * k));
    rrt.back().travelAt100ms = RunRecord::kNaN;
    rrt.back().travelAt1s = 26.0 + 2 * k;
  }
  ScenarioReport report;
  report.scenario = "open";
  report.setup = "4 seeds";
  report.lowerBound.status = LowerBoundStatus::Ok;
  report.lowerBound.length = 10.0;
  report.lowerBound.time = 10.0;
  report.planners = {summarizeRuns(dt, 10.0), summarizeRuns(rrt, 10.0)};
  const std::string text = formatReport(report);
  EXPECT_NE(text.find("=== open: 4 seeds"), std::string::npos);
  EXPECT_NE(text.find("lower bound: path 10.000 m -> 10.000 s"), std::string::npos);
  EXPECT_NE(text.find("dtrrt: travel  1.45   @100ms  1.55   @1s  1.45"), std::string::npos) << text;
  EXPECT_NE(text.find("rrt: travel  2.90   @100ms   inf"), std::string::npos) << text;
  EXPECT_NE(text.find("plan time  0.50   plan CPU time  0.50   travel  0.50"), std::string::npos) << text;
  EXPECT_NE(text.find("travel@100ms (s)"), std::string::npos);
  EXPECT_NE(text.find("plan CPU time (s)"), std::string::npos);
}

TEST(Report, HeadingAwareBoundPrintsBothBoundsAndBothRatios) {
  std::vector<RunRecord> dt;
  for (std::uint64_t k = 0; k < 3; ++k) dt.push_back(solvedRun("dtrrt", k, 0.01, 15.0 + k));
  ScenarioReport report;
  report.scenario = "behind";
  report.lowerBound.status = LowerBoundStatus::Ok;
  report.lowerBound.length = 10.0;
  report.lowerBound.pathTime = 8.0;
  report.lowerBound.headingTime = 12.0;
  report.lowerBound.time = 12.0;
  report.planners = {summarizeRuns(dt, 10.0)};
  const std::string text = formatReport(report);
  EXPECT_NE(text.find("lower bound: path 10.000 m -> 8.000 s"), std::string::npos) << text;
  EXPECT_NE(text.find("; heading-aware -> 12.000 s; used: max -> 12.000 s"), std::string::npos) << text;
  const auto tight = text.find("median travel / lower bound = max(path, heading-aware) (all runs");
  const auto loose = text.find("median travel / path-only lower bound");
  ASSERT_NE(tight, std::string::npos) << text;
  ASSERT_NE(loose, std::string::npos) << text;
  EXPECT_NE(text.find("dtrrt: travel  1.33", tight), std::string::npos) << text;  // 16 / 12
  EXPECT_NE(text.find("dtrrt: travel  2.00", loose), std::string::npos) << text;  // 16 / 8
}
