// scale_bench: the planning core on a warehouse-sized map (issue 13 item 1-2). For a big scenario and a small
// one of the same obstacle density (bench/scenarios/make_scenarios.py: site_100m, site_20m) it prints
//   - the map load (PGM decode and conversion) and the distance field build, median of three;
//   - the process's memory with the big map's field and a planner that has planned on it;
//   - the first solution on each map over the seeds (thread CPU), and the ratio big / small;
//   - the distance field update for 2 m x 2 m patches on the big map, against a full rebuild in the same run.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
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

double wallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// A field of /proc/self/status in MiB (VmRSS, VmHWM), or -1.
double statusMiB(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
  }
  return -1.0;
}

void row(const char* name, const std::vector<double>& v, const char* unit) {
  std::printf("  %-44s p50 %8.1f %s   p95 %8.1f %s   (n %zu)\n", name, eval::percentile(v, 50), unit,
              eval::percentile(v, 95), unit, v.size());
}

struct FirstSolutions {
  std::vector<double> cpuMs;  ///< +inf when unsolved within the cap
  std::vector<double> ratio;  ///< first trajectory / lower bound, solved runs only
  int solved = 0;
};

FirstSolutions firstSolutions(const core::LoadedScenario& sc, const core::RobotLimits& limits, int seeds,
                              double capS) {
  FirstSolutions out;
  auto field = std::make_shared<const core::DistanceField>(sc.grid);
  const double bound = eval::lowerBound(*field, sc.scenario.start, sc.scenario.goal, limits, 0.1).time;
  const core::PlannerParams params;
  for (int seed = 0; seed < seeds; ++seed) {
    core::DtRrtPlanner p(limits, params, static_cast<std::uint64_t>(seed));
    p.setMap(field);
    const auto& s = sc.scenario.start;
    if (p.setProblem({{s.x, s.y, s.theta, 0.0, 0.0}, sc.scenario.goal}) != core::PlanStatus::Accepted) break;
    const double c0 = eval::threadCpuSeconds();
    const auto r = p.solve([&] { return eval::threadCpuSeconds() - c0 >= capS; }, {.stopAtFirstSolution = true});
    const double ms = 1e3 * (eval::threadCpuSeconds() - c0);
    const bool ok = r.status == core::PlanStatus::Solved;
    out.cpuMs.push_back(ok ? ms : std::numeric_limits<double>::infinity());
    if (ok) {
      ++out.solved;
      out.ratio.push_back(r.travelTime / bound);
    }
  }
  std::printf("  %s: lower bound %.2f s, %d of %d solved within %.0f s CPU\n", sc.scenario.name.c_str(), bound,
              out.solved, seeds, capS);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scale_bench: the core on a warehouse-sized map against a small one of the same density"};
  std::string bigFile, smallFile, robotFile;
  int seeds = 10, patches = 40;
  double capS = 10.0;
  app.add_option("big", bigFile, "The big scenario (site_100m)")->required()->check(CLI::ExistingFile);
  app.add_option("small", smallFile, "The small scenario of the same density (site_20m)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--seeds", seeds, "Seeds per map for the first solution")->check(CLI::Range(1, 10000));
  app.add_option("--cap-s", capS, "CPU seconds a run may take for its first solution")->check(CLI::Range(0.1, 600.0));
  app.add_option("--patches", patches, "2 m x 2 m patches for the field update")->check(CLI::Range(1, 100000));
  app.add_option("--robot", robotFile, "Robot file (default: robot.yaml next to the scenario, else the paper's)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto limits = eval::robotLimitsFor(bigFile, robotFile);
    if (!limits) throw std::runtime_error("robot: " + limits.error());
    std::printf("=== load and distance field (median of 3, wall)\n");
    std::vector<double> loadMs, fieldMs;
    core::LoadedScenario big;
    for (int k = 0; k < 3; ++k) {
      const double t0 = wallNow();
      auto loaded = core::loadScenarioWithMap(bigFile);
      const double t1 = wallNow();
      if (!loaded) throw std::runtime_error(bigFile + ": " + loaded.error());
      const core::DistanceField field(loaded->grid);
      const double t2 = wallNow();
      loadMs.push_back(1e3 * (t1 - t0));
      fieldMs.push_back(1e3 * (t2 - t1));
      big = std::move(*loaded);
    }
    const double load = eval::percentile(loadMs, 50), build = eval::percentile(fieldMs, 50);
    std::printf("  %s: %dx%d cells at %.3f m\n", big.scenario.name.c_str(), big.grid.width, big.grid.height,
                big.grid.resolution);
    std::printf("  map load %.0f ms + distance field %.0f ms = %.0f ms (target <= 1000 ms)\n", load, build,
                load + build);

    std::printf("=== first solution (thread CPU)\n");
    auto small = core::loadScenarioWithMap(smallFile);
    if (!small) throw std::runtime_error(smallFile + ": " + small.error());
    const FirstSolutions sSmall = firstSolutions(*small, *limits, seeds, capS);
    const FirstSolutions sBig = firstSolutions(big, *limits, seeds, capS);
    row(("first solution, " + small->scenario.name).c_str(), sSmall.cpuMs, "ms");
    row(("first solution, " + big.scenario.name).c_str(), sBig.cpuMs, "ms");
    row(("first trajectory / bound, " + small->scenario.name).c_str(), sSmall.ratio, "x ");
    row(("first trajectory / bound, " + big.scenario.name).c_str(), sBig.ratio, "x ");
    std::printf("  ratio of medians big / small: %.2f (target <= 2)\n",
                eval::percentile(sBig.cpuMs, 50) / eval::percentile(sSmall.cpuMs, 50));
    std::printf("=== memory\n  after the big map's runs: RSS %.0f MiB, peak %.0f MiB (target for the planner node "
                "<= 1024 MiB)\n",
                statusMiB("VmRSS"), statusMiB("VmHWM"));

    std::printf("=== distance field update, 2 m x 2 m patches on %s (wall)\n", big.scenario.name.c_str());
    core::DistanceField field(big.grid);
    std::mt19937 rng(1);
    const int side = static_cast<int>(2.0 / big.grid.resolution);
    std::vector<double> local, rows, full;
    for (int k = 0; k < patches; ++k) {
      const int x0 = static_cast<int>(rng() % (big.grid.width - side)),
                y0 = static_cast<int>(rng() % (big.grid.height - side));
      // Alternately a box appears and the same place is restored: both directions of change.
      std::vector<std::int8_t> data(static_cast<std::size_t>(side) * side, core::kOccupied);
      const double t0 = wallNow();
      if (!field.applyPatch(x0, y0, side, side, data).ok()) throw std::runtime_error("patch refused");
      local.push_back(1e3 * (wallNow() - t0));
      rows.push_back(static_cast<double>(field.lastPatchCells()));
      for (int j = 0; j < side; ++j) {
        for (int i = 0; i < side; ++i) data[static_cast<std::size_t>(j) * side + i] = big.grid.at(x0 + i, y0 + j);
      }
      const double t1 = wallNow();
      (void)field.applyPatch(x0, y0, side, side, data);
      local.push_back(1e3 * (wallNow() - t1));
      rows.push_back(static_cast<double>(field.lastPatchCells()));
    }
    for (int k = 0; k < 3; ++k) {
      const double t0 = wallNow();
      field.rebuild(field.grid());
      full.push_back(1e3 * (wallNow() - t0));
    }
    row("local update (box appears, box goes)", local, "ms");
    row("cells recomputed", rows, "  ");
    row("full rebuild, same map", full, "ms");
    std::printf("  ratio full / local p50: %.0f\n", eval::percentile(full, 50) / eval::percentile(local, 50));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scale_bench: %s\n", e.what());
    return 2;
  }
}
