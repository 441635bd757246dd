// budget_bench: travel time against the planner node's per-cycle growth budget (issue 12 item 4). The planner
// node's logic (the executive) and the robot's onboard controller run in one loop on simulated time, as in
// the closed-loop tests, but each 100 ms cycle may plan only for the budget's share of the cycle on this
// thread's CPU clock, so the figures are what a node with that budget gets, on this machine's speed.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dtrrt/core/params.hpp"
#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/cpu_clock.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/robot_file.hpp"
#include "dtrrt/eval/statistics.hpp"
#include "executive.hpp"
#include "onboard_controller.hpp"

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
            std::uint64_t seed, const core::DistanceField& field, double cycle) {
  planner::Executive exec(limits, core::PlannerParams{}, planner::ExecutiveParams{}, seed);
  sim::OnboardController robot({limits, {}, 1.0, 1.0});
  Run run;
  if (!exec.setMap(sc.grid).ok()) return run;
  const core::Scenario& s = sc.scenario;
  core::State state{s.start.x, s.start.y, s.start.theta, 0.0, 0.0};
  constexpr double kDt = 0.01, kT0 = 1000.0;
  const int stepsPerCycle = static_cast<int>(std::lround(cycle / kDt));
  double now = kT0, cpu = 0.0;
  exec.setGoal(s.goal, 1, now);
  for (int tick = 0; now < kT0 + 240.0; ++tick) {
    if (tick % stepsPerCycle == 0) {
      const double c0 = threadCpuSeconds();
      const core::StopPredicate stop = [c0, fraction, cycle] {
        return threadCpuSeconds() - c0 >= fraction * cycle;
      };
      auto traj = exec.cycle(now, planner::RobotFeedback{state, now}, std::nullopt, stop);
      exec.improve(now, stop);
      cpu += threadCpuSeconds() - c0;
      if (traj) {
        sim::TimedTrajectory timed{*traj, now, static_cast<std::uint64_t>(tick)};
        for (auto& p : timed.trajectory.points) p.t -= now;
        (void)robot.accept(timed, state, now);
      }
    }
    state = core::integrate(state, robot.update(state, now, kDt), kDt);
    now += kDt;
    if (field.clearance(state.x, state.y) <= limits.radius) ++run.collisions;
    if (s.goal.contains(state.x, state.y)) {
      run.arrived = true;
      run.travel = now - kT0;
      break;
    }
  }
  run.cpuShare = cpu / std::max(1e-9, now - kT0);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Travel time against the planner's per-cycle growth budget (executive + onboard controller)"};
  std::vector<std::string> files;
  std::vector<double> fractions{0.1, 0.3, 1.0};
  int seeds = 10;
  std::string robotFile;
  app.add_option("scenarios", files, "Scenario files")->required()->check(CLI::ExistingFile);
  app.add_option("--budgets", fractions, "Shares of the 100 ms cycle to plan for")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--seeds", seeds, "Seeds per scenario and budget")->check(CLI::Range(1, 10000));
  app.add_option("--robot", robotFile,
                 "Robot file (default: robot.yaml next to the scenario, else the paper's)");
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
        const Run r = mission(*loaded, limits, f, static_cast<std::uint64_t>(seed) + 1, field, kCycle);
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
