#pragma once
// Which robot a scenario is run with, the same way in every benchmark: --robot if given, else robot.yaml next
// to the scenario (the ../shared/scenarios layout), else the core's defaults (the paper's robot).
#include <string>

#include "dtrrt/core/params.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::eval {

/// The robot file to use; empty means the core's defaults.
std::string robotFileFor(const std::string& scenarioPath, const std::string& override);
/// Its limits; the error names the file.
Expected<core::RobotLimits> robotLimitsFor(const std::string& scenarioPath, const std::string& override);

}  // namespace dtrrt::eval
