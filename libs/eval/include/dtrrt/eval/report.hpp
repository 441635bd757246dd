#pragma once
// The benchmark's outputs: per-planner summaries, the paper-style tables, and the CSV rows.
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/run.hpp"
#include "dtrrt/eval/statistics.hpp"

namespace dtrrt::eval {

struct PlannerSummary {
  std::string planner;
  std::size_t runs = 0;
  std::size_t solved = 0;
  std::size_t overTime = 0;  ///< unsolved, or solved after the scenario's time limit
  Summary planTime;          ///< over solved runs (the paper leaves over-time runs out)
  Summary planCpu;           ///< the same on the planning thread's CPU clock
  Summary travel;
  std::optional<Summary> travelAt100ms;  ///< only when the mark applies
  std::optional<Summary> travelAt1s;
  /// Medians over ALL runs, unsolved = +inf: what the targets are judged on.
  double medianTravelAll = Summary::kNaN;
  double medianAt100msAll = Summary::kNaN;
  double medianAt1sAll = Summary::kNaN;
  std::size_t solvedAt100ms = 0;
  std::size_t solvedAt1s = 0;
};

/// overTime uses the plan time on the clock the runs were limited by (cpuClock: RunConfig::cpuClock).
PlannerSummary summarizeRuns(const std::vector<RunRecord>& runs, double timeLimitS, bool cpuClock = false);

struct ScenarioReport {
  std::string scenario;
  std::string setup;  ///< one line: seeds, mode, robot
  /// What "over-time" means here, printed under the table (e.g. when a budget shorter than the time limit
  /// cut the runs: then it counts runs unsolved within the budget). Empty: the scenario's time limit.
  std::string overTimeNote;
  LowerBound lowerBound;
  std::vector<PlannerSummary> planners;
};

/// The tables as printed by dtrrt_bench: one block per planner (plan time, travel, travel at 100 ms / 1 s
/// when they apply), then ratios of median travel to the lower bound and DT-RRT / RRT ratios of medians.
std::string formatReport(const ScenarioReport& report);

/// CSV: exactly
/// scenario,planner,seed,solved,plan_time_s,travel_time_s,travel_at_100ms_s,travel_at_1s_s,iterations,
/// workspace_nodes,state_nodes. An empty field means "does not apply in this mode" (travel_at_* with
/// --first or a shorter budget); "nan" means "applies, but no solution by then". solved is 0 or 1.
std::string csvHeader();
std::string csvRow(const std::string& scenario, const RunRecord& run);

}  // namespace dtrrt::eval
