#pragma once
// Benchmark scenarios (../shared/scenarios format).
#include <string>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/types.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::core {

struct Scenario {
  std::string name;
  std::string path;     ///< the scenario file
  std::string mapPath;  ///< resolved against the scenario file's directory
  Pose2 start;          ///< the robot starts at rest
  Goal goal;
  double timeLimitS = 10.0;
};

Expected<Scenario> loadScenario(const std::string& path);

/// Scenario plus its loaded map.
struct LoadedScenario {
  Scenario scenario;
  OccupancyGrid grid;
};
Expected<LoadedScenario> loadScenarioWithMap(const std::string& path);

}  // namespace dtrrt::core
