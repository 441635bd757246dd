#pragma once
// One timed planning run, as the benchmark (and integration tests) measure it.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "dtrrt/core/planner.hpp"

namespace dtrrt::eval {

/// A problem ready to plan: the shared distance field, the request, the robot and the planner parameters.
struct BenchProblem {
  std::string name;
  std::shared_ptr<const core::DistanceField> field;
  core::PlanRequest request;
  core::RobotLimits limits;
  core::PlannerParams params;
  double timeLimitS = 10.0;  ///< the scenario's time_limit_s
};

enum class RunMode {
  FirstSolution,  ///< stop at the first trajectory that reaches the goal, or at timeLimitS
  Budget,         ///< plan budgetS seconds; record the best travel time at 100 ms and 1 s too
};

struct RunConfig {
  core::PlannerKind kind = core::PlannerKind::DtRrt;
  std::uint64_t seed = 0;
  RunMode mode = RunMode::FirstSolution;
  double budgetS = 1.0;    ///< Budget mode only
  bool keepTrees = false;  ///< copy the final trees into RunRecord::trees (for pictures)
  /// Time limits and marks on this thread's CPU clock instead of the wall clock: figures that do not depend
  /// on what else runs on a shared machine. Plan times are recorded on both clocks either way.
  bool cpuClock = false;
};

struct RunRecord {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string planner;  ///< Planner::name()
  std::uint64_t seed = 0;
  bool solved = false;        ///< a trajectory reached the goal within the run
  double planTimeS = kNaN;    ///< wall time from setProblem to the first solution (NaN when unsolved)
  double planCpuS = kNaN;     ///< the same on the planning thread's CPU clock
  double travelTimeS = kNaN;  ///< first solution (FirstSolution) or best at the end of the budget (Budget)
  /// Best travel time at the 100 ms / 1 s marks. nullopt: the mark does not apply (FirstSolution mode, or a
  /// budget shorter than the mark); NaN: no solution by then.
  std::optional<double> travelAt100ms;
  std::optional<double> travelAt1s;
  std::uint64_t iterations = 0;  ///< since setProblem
  std::size_t workspaceNodes = 0;
  std::size_t stateNodes = 0;
  core::PlanStatus status = core::PlanStatus::NoProblem;  ///< of the last solve call
  std::string error;                                      ///< non-empty when the run could not start
  core::Trajectory trajectory;                            ///< the final best trajectory
  std::optional<core::TreeView> trees;                    ///< when RunConfig::keepTrees
};

/// Builds the planner, sets map and problem, and plans as the config says. Never throws on planner statuses:
/// a failed setProblem is reported in RunRecord::error.
RunRecord runOnce(const BenchProblem& problem, const RunConfig& config);

const char* plannerName(core::PlannerKind kind);

}  // namespace dtrrt::eval
