// repair_bench: how fast the planner has a valid trajectory again after an obstacle drops onto it (issue 12
// item 3). Per scenario and seed: plan, commit the first segment as the node does, then patch the map with a
// disc across the best trajectory beyond the committed part and time the repair: the patch (distance field
// update, deletion of the colliding nodes and their descendants, reconnection of the orphans, the best goal
// node found again) and the trajectory out of it; when no goal node survives, growth until one reaches the
// goal again. The repaired trajectory is checked against the patched map.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "dtrrt/core/dtrrt.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/cpu_clock.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/robot_file.hpp"
#include "dtrrt/eval/statistics.hpp"

namespace {
using namespace dtrrt;

using eval::threadCpuSeconds;
double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Sample {
  double patchMs, totalMs, totalCpuMs, fieldMs;
  bool regrown, valid;
};

core::TrajectoryPoint pointAt(const core::Trajectory& t, double time) {
  for (const auto& p : t.points) {
    if (p.t >= time) return p;
  }
  return t.points.back();
}

bool trajectoryFree(const core::Trajectory& t, const core::DistanceField& f, double radius) {
  return std::all_of(t.points.begin(), t.points.end(),
                     [&](const auto& p) { return f.clearance(p.x, p.y) > radius; });
}

void runScenario(const std::string& file, const std::string& robotFile, int seeds, double planS,
                 double obstacleRadius) {
  auto loaded = core::loadScenarioWithMap(file);
  if (!loaded) {
    std::fprintf(stderr, "repair_bench: %s: %s\n", file.c_str(), loaded.error().c_str());
    return;
  }
  const auto robot = eval::robotLimitsFor(file, robotFile);
  if (!robot) {
    std::fprintf(stderr, "repair_bench: robot: %s\n", robot.error().c_str());
    return;
  }
  const core::RobotLimits limits = *robot;
  const core::PlannerParams params;
  const core::Scenario& sc = loaded->scenario;
  const core::OccupancyGrid& g = loaded->grid;
  std::vector<Sample> samples;
  int skipped = 0, blocked = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    core::DtRrtPlanner p(limits, params, static_cast<std::uint64_t>(seed));
    // Its own field, as in the node, so that the patch updates it in place rather than copying a shared one.
    (void)p.setMap(g);
    const core::State start{sc.start.x, sc.start.y, sc.start.theta, 0.0, 0.0};
    if (p.setProblem({start, sc.goal}) != core::PlanStatus::Accepted) return;
    const double c0 = threadCpuSeconds();
    p.solve([&] { return threadCpuSeconds() - c0 >= planS; });
    const core::TargetUpdate u = p.updateTargetTrajectory(start);
    if (u.status != core::PlanStatus::Solved) {
      ++skipped;
      continue;
    }
    // The obstacle: a disc on the trajectory, 40 % of the way from the end of the committed part to the goal.
    const double t = u.committedUntil + 0.4 * (u.trajectory.duration() - u.committedUntil);
    const core::TrajectoryPoint at = pointAt(u.trajectory, t);
    if (std::hypot(at.x - sc.goal.x, at.y - sc.goal.y) < sc.goal.radius + obstacleRadius + limits.radius) {
      ++skipped;
      continue;
    }
    const int r = static_cast<int>(std::ceil(obstacleRadius / g.resolution));
    const int ci = static_cast<int>((at.x - g.origin.x) / g.resolution);
    const int cj = static_cast<int>((at.y - g.origin.y) / g.resolution);
    const int x0 = std::max(0, ci - r), y0 = std::max(0, cj - r);
    const int w = std::min(g.width, ci + r + 1) - x0, h = std::min(g.height, cj + r + 1) - y0;
    std::vector<std::int8_t> data(static_cast<std::size_t>(w) * h);
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const double x = g.origin.x + (x0 + i + 0.5) * g.resolution,
                     y = g.origin.y + (y0 + j + 0.5) * g.resolution;
        const bool in = std::hypot(x - at.x, y - at.y) <= obstacleRadius;
        data[static_cast<std::size_t>(j) * w + i] = in ? std::int8_t{100} : g.at(x0 + i, y0 + j);
      }
    }
    // The distance field alone, on a copy made beforehand (what the patch costs before the trees are touched).
    core::DistanceField copy(p.checker()->field());
    const double f0 = wallNow();
    (void)copy.applyPatch(x0, y0, w, h, data);
    const double fieldMs = 1e3 * (wallNow() - f0);
    // A disc that closes the only way (narrow's doorway) leaves nothing to repair: not counted.
    if (eval::lowerBound(copy, {u.trajectory.points.front().x, u.trajectory.points.front().y}, sc.goal,
                         limits.radius, limits.maxV, limits.maxAccel)
            .status != eval::LowerBoundStatus::Ok) {
      ++blocked;
      continue;
    }
    const double w0 = wallNow(), cpu0 = threadCpuSeconds();
    if (!p.applyMapPatch(x0, y0, w, h, data).ok()) {
      ++skipped;
      continue;
    }
    core::PlanResult best = p.bestSolution();
    const double patchMs = 1e3 * (wallNow() - w0);
    const bool regrown = best.status != core::PlanStatus::Solved;
    if (regrown) {
      const double c1 = threadCpuSeconds();
      best = p.solve([&] { return threadCpuSeconds() - c1 >= 1.0; }, {.stopAtFirstSolution = true});
    }
    const double totalMs = 1e3 * (wallNow() - w0), totalCpuMs = 1e3 * (threadCpuSeconds() - cpu0);
    const bool valid = best.status == core::PlanStatus::Solved &&
                       trajectoryFree(best.trajectory, p.checker()->field(), limits.radius);
    samples.push_back({patchMs, totalMs, totalCpuMs, fieldMs, regrown, valid});
  }
  std::vector<double> patch, total, totalCpu, fieldOnly;
  int regrown = 0, invalid = 0;
  for (const auto& s : samples) {
    patch.push_back(s.patchMs);
    total.push_back(s.totalMs);
    totalCpu.push_back(s.totalCpuMs);
    fieldOnly.push_back(s.fieldMs);
    regrown += s.regrown ? 1 : 0;
    invalid += s.valid ? 0 : 1;
  }
  std::printf(
      "=== %s: %zu repairs (%d seeds skipped, %d where the disc closed the way), obstacle r %.2f m "
      "dropped on the trajectory\n",
      sc.name.c_str(), samples.size(), skipped, blocked, obstacleRadius);
  if (samples.empty()) return;
  auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("  %-46s p50 %7.2f ms   p95 %7.2f ms   max %7.2f ms\n", name, eval::percentile(v, 50),
                eval::percentile(v, 95), *std::max_element(v.begin(), v.end()));
  };
  row("distance field update alone", fieldOnly);
  row("patch -> valid trajectory (trees repaired)", patch);
  row("patch -> trajectory to the goal (wall)", total);
  row("patch -> trajectory to the goal (CPU)", totalCpu);
  std::printf("  regrowth needed (no goal node survived): %d of %zu; invalid or unsolved after: %d\n",
              regrown, samples.size(), invalid);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Repair after a map patch: time from an obstacle dropped onto the trajectory to a valid one"};
  std::vector<std::string> files;
  int seeds = 50;
  double planS = 0.5, radius = 0.3;
  std::string robot;
  app.add_option("scenarios", files, "Scenario files")->required()->check(CLI::ExistingFile);
  app.add_option("--seeds", seeds, "Seeds per scenario")->check(CLI::Range(1, 100000));
  app.add_option("--plan-s", planS, "CPU seconds of planning before the obstacle")
      ->check(CLI::Range(0.01, 60.0));
  app.add_option("--radius", radius, "Obstacle radius (m)")->check(CLI::Range(0.05, 5.0));
  app.add_option("--robot", robot, "Robot file (default: robot.yaml next to the scenario, else the paper's)");
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& f : files) runScenario(f, robot, seeds, planS, radius);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "repair_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
