#include "bench_scenario.hpp"

#include <memory>

#include "dtrrt/core/params.hpp"
#include "dtrrt/eval/robot_file.hpp"

namespace dtrrt::bench {
namespace {

using Result = Expected<PreparedScenario>;

Expected<void> loadRobotAndParams(const std::string& robotFile, const BenchOptions& o,
                                  eval::BenchProblem& p) {
  if (!robotFile.empty()) {
    auto limits = core::loadRobotLimits(robotFile);
    if (!limits) return Error{"robot: " + limits.error()};
    p.limits = *limits;
  }
  const std::string paramsFile = !o.paramsFile.empty() ? o.paramsFile : robotFile;
  if (!paramsFile.empty()) {
    auto params = core::loadPlannerParams(paramsFile);
    if (!params) return Error{"planner parameters: " + params.error()};
    p.params = *params;
  }
  return {};
}

Expected<void> checkProblem(const PreparedScenario& s) {
  const auto& sc = s.loaded.scenario;
  std::string message;
  const core::PlanStatus st =
      core::checkRequest(s.problem.request, *s.problem.field, s.problem.limits, message);
  if (st == core::PlanStatus::Accepted) return {};
  std::string what = core::toString(st);
  if (st == core::PlanStatus::GoalInCollision || st == core::PlanStatus::GoalOutsideMap) {
    what += " (field 'goal': x " + std::to_string(sc.goal.x) + ", y " + std::to_string(sc.goal.y) + ")";
  } else if (st == core::PlanStatus::StartInCollision || st == core::PlanStatus::StartOutsideMap) {
    what += " (field 'start': x " + std::to_string(sc.start.x) + ", y " + std::to_string(sc.start.y) + ")";
  }
  return Error{sc.path + ": " + what + (message.empty() ? "" : ": " + message)};
}

}  // namespace

Expected<PreparedScenario> prepareScenario(const std::string& path, const BenchOptions& o) {
  auto loaded = core::loadScenarioWithMap(path);
  if (!loaded) return Result::failure(loaded.error());
  PreparedScenario s;
  s.loaded = std::move(loaded).value();
  const core::Scenario& sc = s.loaded.scenario;
  eval::BenchProblem& p = s.problem;
  const std::string robotFile = eval::robotFileFor(path, o.robotFile);
  s.robotSource = robotFile.empty() ? "core defaults" : robotFile;
  if (auto err = loadRobotAndParams(robotFile, o, p); !err) return Result::failure(path + ": " + err.error());
  p.name = sc.name;
  p.timeLimitS = sc.timeLimitS;
  p.request.start = {sc.start.x, sc.start.y, sc.start.theta, 0.0, 0.0};
  p.request.goal = sc.goal;
  if (s.loaded.grid.origin.theta != 0.0)
    return Result::failure(sc.mapPath + ": rotated map origins are not supported");
  p.field = std::make_shared<const core::DistanceField>(s.loaded.grid);
  if (auto err = checkProblem(s); !err) return Result::failure(err.error());
  // Heading-aware, and valid for the planner's cycle-by-cycle trajectories (see lower_bound.hpp).
  s.lowerBound = eval::lowerBound(*p.field, sc.start, sc.goal, p.limits, p.params.controlCycle);
  if (s.lowerBound.status != eval::LowerBoundStatus::Ok) {
    return Result::failure(path + ": " + eval::toString(s.lowerBound.status) + ": " + s.lowerBound.message);
  }
  return s;
}

}  // namespace dtrrt::bench
