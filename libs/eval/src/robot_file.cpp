#include "dtrrt/eval/robot_file.hpp"

#include <filesystem>

namespace dtrrt::eval {

std::string robotFileFor(const std::string& scenarioPath, const std::string& override) {
  if (!override.empty()) return override;
  const auto beside = std::filesystem::path(scenarioPath).parent_path() / "robot.yaml";
  return std::filesystem::exists(beside) ? beside.string() : std::string();
}

Expected<core::RobotLimits> robotLimitsFor(const std::string& scenarioPath, const std::string& override) {
  const std::string file = robotFileFor(scenarioPath, override);
  if (file.empty()) return core::RobotLimits{};
  auto limits = core::loadRobotLimits(file);
  if (!limits) return Error{file + ": " + limits.error()};
  return *limits;
}

}  // namespace dtrrt::eval
