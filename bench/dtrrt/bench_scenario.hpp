#pragma once
// Turning a scenario file into a problem the runs can share: map, field, robot, parameters, lower bound.
#include <string>

#include "bench_options.hpp"
#include "dtrrt/core/scenario.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/run.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::bench {

struct PreparedScenario {
  core::LoadedScenario loaded;
  eval::BenchProblem problem;
  std::string robotSource;  ///< the file the robot came from, or "core defaults"
  eval::LowerBound lowerBound;
};

/// Loads and checks everything; the error names the file or field at fault (missing file, bad YAML, start or
/// goal in an obstacle or outside the map, unreachable goal).
Expected<PreparedScenario> prepareScenario(const std::string& path, const BenchOptions& options);

}  // namespace dtrrt::bench
