#include "dtrrt/eval/run.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "dtrrt/eval/cpu_clock.hpp"

namespace dtrrt::eval {
namespace {

/// Seconds on the wall clock or on this thread's CPU clock (immune to other processes on a shared machine).
double now(bool cpu) {
  if (!cpu) return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  return threadCpuSeconds();
}

/// Statuses of a planner that can plan (as opposed to a rejected map or request).
bool isPlanningStatus(core::PlanStatus s) {
  return s == core::PlanStatus::Solved || s == core::PlanStatus::Approximate ||
         s == core::PlanStatus::NoSolution;
}

/// Drives one planner through the time marks, keeping the first-solution time.
class TimedRun {
 public:
  TimedRun(core::Planner& planner, RunRecord& record, bool cpuClock)
      : planner_(planner), rec_(record), cpu_(cpuClock) {}

  void start() {
    t0_ = now(cpu_);
    wall0_ = now(false);
    cpu0_ = now(true);
  }
  double elapsed() const { return now(cpu_) - t0_; }

  /// Plans until `markS` after start(); while unsolved, each solve call stops at the first solution so that
  /// its time is known to within one iteration.
  void planUntil(double markS, bool stopAtFirst) {
    const auto stop = [this, markS] { return elapsed() >= markS; };
    while (!rec_.solved && elapsed() < markS) {
      absorb(planner_.solve(stop, core::SolveLimits{.stopAtFirstSolution = true}));
      if (last_.status == core::PlanStatus::Solved) {
        rec_.solved = true;
        rec_.planTimeS = now(false) - wall0_;
        rec_.planCpuS = now(true) - cpu0_;
      } else if (isFailure(last_.status)) {
        return;
      }
    }
    if (!stopAtFirst && rec_.solved && elapsed() < markS) absorb(planner_.solve(stop));
  }

  double bestTravel() const { return rec_.solved ? last_.travelTime : RunRecord::kNaN; }
  const core::PlanResult& last() const { return last_; }

 private:
  static bool isFailure(core::PlanStatus s) { return !isPlanningStatus(s); }
  void absorb(core::PlanResult r) {
    // An anytime planner's best only improves; keep the better one in case a call returns less.
    if (last_.status == core::PlanStatus::Solved && r.status == core::PlanStatus::Solved &&
        r.travelTime > last_.travelTime) {
      last_.iterations = r.iterations;
      last_.totalIterations = r.totalIterations;
      last_.workspaceNodes = r.workspaceNodes;
      last_.stateNodes = r.stateNodes;
      return;
    }
    last_ = std::move(r);
  }

  core::Planner& planner_;
  RunRecord& rec_;
  core::PlanResult last_;
  bool cpu_;
  double t0_ = 0.0, wall0_ = 0.0, cpu0_ = 0.0;
};

void fillCounts(RunRecord& rec, const core::PlanResult& r) {
  rec.status = r.status;
  rec.iterations = r.totalIterations;
  rec.workspaceNodes = r.workspaceNodes;
  rec.stateNodes = r.stateNodes;
  rec.trajectory = r.trajectory;
  rec.travelTimeS = rec.solved ? r.travelTime : RunRecord::kNaN;
}

}  // namespace

const char* plannerName(core::PlannerKind kind) {
  return kind == core::PlannerKind::DtRrt ? "dtrrt" : "rrt";
}

RunRecord runOnce(const BenchProblem& problem, const RunConfig& config) {
  RunRecord rec;
  rec.seed = config.seed;
  rec.planner = plannerName(config.kind);
  auto planner = core::makePlanner(config.kind, problem.limits, problem.params, config.seed);
  if (!planner) {
    rec.error = "makePlanner returned no planner";
    return rec;
  }
  rec.planner = planner->name();
  planner->setMap(problem.field);
  TimedRun run(*planner, rec, config.cpuClock);
  run.start();
  const core::PlanStatus set = planner->setProblem(problem.request);
  if (set != core::PlanStatus::Accepted) {
    rec.status = set;
    rec.error = std::string("setProblem failed: ") + core::toString(set);
    return rec;
  }
  if (config.mode == RunMode::FirstSolution) {
    run.planUntil(problem.timeLimitS, true);
  } else {
    const double budget = config.budgetS;
    run.planUntil(std::min(0.1, budget), false);
    if (budget >= 0.1) rec.travelAt100ms = run.bestTravel();
    run.planUntil(std::min(1.0, budget), false);
    if (budget >= 1.0) rec.travelAt1s = run.bestTravel();
    run.planUntil(budget, false);
  }
  fillCounts(rec, run.last());
  if (config.keepTrees) rec.trees = planner->treeView();
  return rec;
}

}  // namespace dtrrt::eval
