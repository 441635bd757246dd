// budget_bench: travel time against the planner node's per-cycle growth budget (issue 12 item 4). The planner
// node's logic, the onboard controller and the base run in the closed loop on simulated time
// (dtrrt/closed_loop), as in the closed-loop tests, but each 100 ms cycle may plan only for the budget's
// share of the cycle on this thread's CPU clock, so the figures are what a node with that budget gets, on
// this machine's speed.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dtrrt/closed_loop/closed_loop.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/cpu_clock.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/robot_file.hpp"
#include "dtrrt/eval/statistics.hpp"

namespace {
using namespace dtrrt;

using eval::threadCpuSeconds;

struct Run {
  bool arrived = false;
  double travel = 0.0;  // s from the goal request to the robot entering the goal region
  double cpuShare = 0.0;
  int collisions = 0;
};

Run mission(const core::LoadedScenario& sc, const core::RobotLimits& limits, double fraction,
            std::uint64_t seed, double cycle, bool idealBase) {
  const core::Scenario& s = sc.scenario;
  closed_loop::LoopOptions options;
  options.seed = seed;
  options.idealBase = idealBase;
  options.controller.collisionMonitor = false;
  closed_loop::ClosedLoop loop(limits, sc.grid, {}, {s.start.x, s.start.y, s.start.theta, 0.0, 0.0}, options);
  double cpu = 0.0;
  // Each cycle may plan for the budget's share of the cycle on this thread's CPU clock.
  loop.setPlannerStop([&cpu, fraction, cycle] {
    const double c0 = threadCpuSeconds();
    return core::StopPredicate([c0, &cpu, fraction, cycle, last = std::make_shared<double>(c0)] {
      const double t = threadCpuSeconds();
      cpu += t - *last;
      *last = t;
      return t - c0 >= fraction * cycle;
    });
  });
  Run run;
  const double t0 = loop.now();
  loop.exec().setGoal(s.goal, 1, t0);
  while (loop.now() < t0 + 240.0) {
    loop.step();
    if (loop.clearance() <= 0.0) ++run.collisions;
    if (s.goal.contains(loop.truth().x, loop.truth().y)) {
      run.arrived = true;
      run.travel = loop.now() - t0;
      break;
    }
  }
  run.cpuShare = cpu / std::max(1e-9, loop.now() - t0);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Travel time against the planner's per-cycle growth budget (executive + onboard controller)"};
  std::vector<std::string> files;
  std::vector<double> fractions{0.1, 0.3, 1.0};
  int seeds = 10;
  std::string robotFile;
  bool idealBase = false;
  app.add_option("scenarios", files, "Scenario files")->required()->check(CLI::ExistingFile);
  app.add_option("--budgets", fractions, "Shares of the 100 ms cycle to plan for")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--seeds", seeds, "Seeds per scenario and budget")->check(CLI::Range(1, 10000));
  app.add_option("--robot", robotFile,
                 "Robot file (default: robot.yaml next to the scenario, else the paper's)");
  app.add_flag("--ideal-base", idealBase, "No delay, lag or odometry drift (default: a real base's)");
  CLI11_PARSE(app, argc, argv);
  constexpr double kCycle = 0.1;
  std::printf("%-12s %7s %6s %10s %10s %10s %8s %8s %10s\n", "scenario", "budget", "n", "arrived",
              "travel p50", "travel p95", "x bound", "CPU", "collisions");
  for (const auto& file : files) {
    auto loaded = core::loadScenarioWithMap(file);
    if (!loaded) {
      std::fprintf(stderr, "budget_bench: %s: %s\n", file.c_str(), loaded.error().c_str());
      continue;
    }
    const auto robot = eval::robotLimitsFor(file, robotFile);
    if (!robot) {
      std::fprintf(stderr, "budget_bench: robot: %s\n", robot.error().c_str());
      return 2;
    }
    const core::RobotLimits limits = *robot;
    const core::DistanceField field(loaded->grid);
    const core::Scenario& s = loaded->scenario;
    const double bound = eval::lowerBound(field, s.start, s.goal, limits, kCycle).time;
    for (const double f : fractions) {
      std::vector<double> travel, cpu;
      int arrived = 0, collisions = 0;
      for (int seed = 0; seed < seeds; ++seed) {
        const Run r = mission(*loaded, limits, f, static_cast<std::uint64_t>(seed) + 1, kCycle, idealBase);
        if (r.arrived) {
          ++arrived;
          travel.push_back(r.travel);
        }
        cpu.push_back(r.cpuShare);
        collisions += r.collisions;
      }
      const double p50 = travel.empty() ? NAN : eval::percentile(travel, 50);
      const double p95 = travel.empty() ? NAN : eval::percentile(travel, 95);
      std::printf("%-12s %6.0f%% %6d %7d/%-2d %9.2fs %9.2fs %8.2f %7.0f%% %10d\n", s.name.c_str(), 100 * f,
                  seeds, arrived, seeds, p50, p95, p50 / bound, 100 * eval::percentile(cpu, 50), collisions);
      std::fflush(stdout);
    }
  }
  return 0;
}
