// dtrrt_bench: the paper's tables (Tables I-III) and pictures (Figs. 8, 10, 12) for any set of scenarios,
// DT-RRT and the RRT baseline in the same process. See bench/dtrrt/README.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "bench_options.hpp"
#include "bench_scenario.hpp"
#include "dtrrt/atomic_file.hpp"
#include "dtrrt/eval/report.hpp"
#include "dtrrt/eval/svg.hpp"
#include "progress.hpp"

namespace dtrrt::bench {
namespace {

/// The CSV's rows so far, written whole over the file after every scenario: a reader never sees a torn row,
/// and a long run that is stopped keeps the scenarios it finished.
struct CsvFile {
  std::string path;
  std::string text;
  Expected<void> save() const { return writeFileAtomically(path, text); }
};

std::string setupLine(const PreparedScenario& s, const BenchOptions& o) {
  const auto& l = s.problem.limits;
  char buf[512];
  const std::string mode = o.mode == eval::RunMode::FirstSolution
                               ? "--first (cap " + std::to_string(s.problem.timeLimitS).substr(0, 5) + " s)"
                               : "--budget-s " + std::to_string(o.budgetS).substr(0, 6);
  std::snprintf(buf, sizeof buf,
                "%d seeds, %s, %s clock, robot %s (r %.2f m, v %.2f m/s, a %.2f m/s^2) from %s", o.seeds,
                mode.c_str(), o.cpuClock ? "CPU" : "wall", l.name.c_str(), l.radius, l.maxV, l.maxAccel,
                s.robotSource.c_str());
  return buf;
}

std::vector<core::Point2> pathOf(const core::Trajectory& t) {
  std::vector<core::Point2> path;
  for (std::size_t k = 0; k < t.points.size(); k += 2) path.push_back({t.points[k].x, t.points[k].y});
  if (!t.points.empty()) path.push_back({t.points.back().x, t.points.back().y});
  return path;
}

/// Seed 0's trees and trajectory over the trajectories of all runs (the paper's Figs. 8, 10, 12).
void writePicture(const PreparedScenario& s, const eval::RunRecord& run,
                  std::vector<std::vector<core::Point2>> allPaths, const BenchOptions& o) {
  eval::SvgScene scene;
  scene.grid = &s.loaded.grid;
  if (run.trees) scene.trees = &*run.trees;
  scene.trajectory = &run.trajectory;
  scene.runPaths = std::move(allPaths);
  scene.lowerBoundPath = s.lowerBound.path;
  scene.start = s.loaded.scenario.start;
  scene.goal = s.loaded.scenario.goal;
  scene.robotRadius = s.problem.limits.radius;
  char title[256];
  std::snprintf(title, sizeof title, "%s / %s: %zu runs; trees of seed %llu (%s, travel %.2f s, plan %.3f s)",
                s.loaded.scenario.name.c_str(), run.planner.c_str(), scene.runPaths.size(),
                static_cast<unsigned long long>(run.seed), run.solved ? "solved" : "NOT solved",
                run.travelTimeS, run.planTimeS);
  scene.title = title;
  const auto file = std::filesystem::path(o.svgDir) / (s.loaded.scenario.name + "_" + run.planner + ".svg");
  if (auto err = eval::writeSvg(file.string(), scene); !err) std::cerr << "warning: " << err.error() << "\n";
}

std::vector<eval::RunRecord> runPlanner(const PreparedScenario& s, core::PlannerKind kind,
                                        const BenchOptions& o, CsvFile* csv) {
  std::vector<eval::RunRecord> runs;
  std::vector<std::vector<core::Point2>> paths;
  std::optional<eval::RunRecord> pictured;
  ProgressBar bar(s.loaded.scenario.name + " " + eval::plannerName(kind), o.seeds, o.progress);
  int solved = 0;
  for (int seed = 0; seed < o.seeds; ++seed) {
    const bool picture = seed == 0 && !o.svgDir.empty();
    eval::RunConfig cfg{kind, static_cast<std::uint64_t>(seed), o.mode, o.budgetS, picture, o.cpuClock};
    eval::RunRecord run = eval::runOnce(s.problem, cfg);
    if (!run.error.empty())
      std::cerr << "\n" << s.loaded.scenario.path << " seed " << seed << ": " << run.error << "\n";
    if (!o.svgDir.empty() && run.solved) paths.push_back(pathOf(run.trajectory));
    if (picture) pictured = run;
    run.trees.reset();
    run.trajectory = {};
    solved += run.solved ? 1 : 0;
    if (csv != nullptr) csv->text += eval::csvRow(s.loaded.scenario.name, run) + "\n";
    runs.push_back(std::move(run));
    bar.update(seed + 1, solved);
  }
  if (pictured) writePicture(s, *pictured, std::move(paths), o);
  return runs;
}

bool benchScenario(const std::string& path, const BenchOptions& o, CsvFile* csv) {
  auto prepared = prepareScenario(path, o);
  if (!prepared) {
    std::cerr << "error: " << prepared.error() << " (scenario skipped)\n";
    std::cout << "=== " << path << ": SKIPPED: " << prepared.error() << "\n\n" << std::flush;
    return false;
  }
  const PreparedScenario& s = *prepared;
  eval::ScenarioReport report{s.loaded.scenario.name, setupLine(s, o), {}, s.lowerBound, {}};
  // A budget shorter than the time limit cuts runs before the limit: over-time then means "unsolved in
  // budget".
  double limit = s.problem.timeLimitS;
  if (o.mode == eval::RunMode::Budget && o.budgetS < limit) {
    limit = o.budgetS;
    report.overTimeNote = "runs unsolved within the " + std::to_string(o.budgetS).substr(0, 5) +
                          " s budget (shorter than time_limit_s)";
  }
  bool ok = true;
  for (core::PlannerKind kind : o.planners) {
    const auto runs = runPlanner(s, kind, o, csv);
    for (const auto& r : runs) ok = ok && r.error.empty();
    report.planners.push_back(eval::summarizeRuns(runs, limit, o.cpuClock));
  }
  std::cout << eval::formatReport(report) << "\n" << std::flush;
  if (csv != nullptr) {
    if (auto saved = csv->save(); !saved) {
      std::cerr << "error: " << saved.error() << "\n";
      ok = false;
    }
  }
  return ok;
}

int run(const BenchOptions& o) {
  std::optional<CsvFile> csvFile;
  if (!o.csvFile.empty()) {
    csvFile = CsvFile{o.csvFile, eval::csvHeader() + "\n"};
    // The header now, so that an unwritable path stops the run before any planning.
    if (auto saved = csvFile->save(); !saved) {
      std::cerr << "error: " << saved.error() << "\n";
      return 2;
    }
  }
  if (!o.svgDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.svgDir, ec);
    if (ec) {
      std::cerr << "error: cannot create SVG directory " << o.svgDir << ": " << ec.message() << "\n";
      return 2;
    }
  }
  int failed = 0;
  for (const std::string& path : o.scenarios) {
    try {
      failed += benchScenario(path, o, csvFile ? &*csvFile : nullptr) ? 0 : 1;
    } catch (const std::exception& e) {
      std::cerr << "error: " << path << ": " << e.what() << " (scenario skipped)\n";
      ++failed;
    }
  }
  if (failed > 0) std::cerr << failed << " of " << o.scenarios.size() << " scenarios failed\n";
  return failed > 0 ? 1 : 0;
}

}  // namespace
}  // namespace dtrrt::bench

int main(int argc, char** argv) {
  int exitCode = 0;
  const auto options = dtrrt::bench::parseOptions(argc, argv, exitCode);
  if (!options) return exitCode;
  try {
    return dtrrt::bench::run(*options);
  } catch (const std::exception& e) {
    std::cerr << "dtrrt_bench: fatal: " << e.what() << "\n";
    return 1;
  }
}
