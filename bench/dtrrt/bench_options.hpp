#pragma once
// Command line of dtrrt_bench, parsed in one place.
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/core/planner.hpp"
#include "dtrrt/eval/run.hpp"

namespace dtrrt::bench {

struct BenchOptions {
  std::vector<core::PlannerKind> planners{core::PlannerKind::DtRrt, core::PlannerKind::Rrt};
  int seeds = 100;
  eval::RunMode mode = eval::RunMode::FirstSolution;
  double budgetS = 1.0;
  std::string robotFile;   ///< empty: robot.yaml next to each scenario, else the core defaults
  std::string paramsFile;  ///< empty: the `planner:` keys of the robot file, else the core defaults
  std::string csvFile;
  std::string svgDir;
  bool progress = true;
  bool cpuClock = false;  ///< --clock cpu: limits and marks on the planning thread's CPU clock
  std::vector<std::string> scenarios;
};

/// Parses argv. On --help or a bad command line returns nullopt with the exit code (0 for --help, 2 for an
/// error) in exitCode; CLI11 prints the message.
std::optional<BenchOptions> parseOptions(int argc, char** argv, int& exitCode);

}  // namespace dtrrt::bench
