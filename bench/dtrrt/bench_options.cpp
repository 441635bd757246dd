#include "bench_options.hpp"

#include <CLI/CLI.hpp>

namespace dtrrt::bench {

std::optional<BenchOptions> parseOptions(int argc, char** argv, int& exitCode) {
  BenchOptions o;
  CLI::App app{
      "dtrrt_bench: plans every scenario with DT-RRT and/or the RRT baseline over seeds 0..N-1 and prints "
      "the "
      "paper's tables (mean, std, median, p95, min, max, over-time), the travel-time lower bound and "
      "ratios."};
  std::string planner = "both";
  app.add_option("--planner", planner, "dtrrt, rrt or both")
      ->check(CLI::IsMember({"dtrrt", "rrt", "both"}))
      ->capture_default_str();
  app.add_option("--seeds", o.seeds, "runs per scenario and planner (seeds 0..N-1)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  bool firstFlag = false;
  auto* first = app.add_flag("--first", firstFlag, "stop each run at the first solution (the default mode)");
  auto* budget = app.add_option("--budget-s", o.budgetS,
                                "plan S seconds per run; also records the best travel time at 100 ms and 1 s")
                     ->check(CLI::PositiveNumber);
  first->excludes(budget);
  app.add_option("--robot", o.robotFile, "robot YAML (default: robot.yaml next to each scenario)")
      ->check(CLI::ExistingFile);
  app.add_option("--params", o.paramsFile,
                 "planner parameters YAML (default: planner: keys of the robot file)")
      ->check(CLI::ExistingFile);
  app.add_option("--csv", o.csvFile, "write one row per run to this CSV file");
  app.add_option("--svg-dir", o.svgDir, "write SCENARIO_PLANNER.svg pictures (seed 0) into this directory");
  std::string clock = "wall";
  app.add_option("--clock", clock,
                 "wall, or cpu: time limits and marks on the planning thread's CPU clock (shared machines)")
      ->check(CLI::IsMember({"wall", "cpu"}))
      ->capture_default_str();
  app.add_flag("--no-progress{false}", o.progress, "no progress bar on stderr");
  app.add_option("scenarios", o.scenarios, "SCENARIO.scenario.yaml files")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    exitCode = app.exit(e);
    if (exitCode != 0) exitCode = 2;
    return std::nullopt;
  }
  if (*budget) o.mode = eval::RunMode::Budget;
  o.cpuClock = clock == "cpu";
  if (planner == "dtrrt") o.planners = {core::PlannerKind::DtRrt};
  if (planner == "rrt") o.planners = {core::PlannerKind::Rrt};
  exitCode = 0;
  return o;
}

}  // namespace dtrrt::bench
