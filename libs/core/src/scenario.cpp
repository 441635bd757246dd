#include "dtrrt/core/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "dtrrt/core/map_loader.hpp"

namespace dtrrt::core {

Expected<Scenario> loadScenario(const std::string& path) {
  using R = Expected<Scenario>;
  namespace fs = std::filesystem;
  Scenario s;
  s.path = path;
  try {
    if (!fs::exists(path)) return R::failure("scenario file not found: " + path);
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) return R::failure(path + ": expected a YAML mapping");
    for (const char* key : {"map", "start", "goal"}) {
      if (!root[key]) return R::failure(path + ": missing key '" + key + "'");
    }
    s.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().stem().string();
    const fs::path map = root["map"].as<std::string>();
    s.mapPath = map.is_absolute() ? map.string() : (fs::path(path).parent_path() / map).string();
    const YAML::Node st = root["start"];
    s.start = {st["x"].as<double>(), st["y"].as<double>(), st["theta"] ? st["theta"].as<double>() : 0.0};
    const YAML::Node g = root["goal"];
    s.goal = {g["x"].as<double>(), g["y"].as<double>(), g["radius"] ? g["radius"].as<double>() : 0.5};
    if (root["time_limit_s"]) s.timeLimitS = root["time_limit_s"].as<double>();
  } catch (const std::exception& e) {
    return R::failure(path + ": bad scenario: " + e.what());
  }
  for (double v : {s.start.x, s.start.y, s.start.theta, s.goal.x, s.goal.y, s.goal.radius, s.timeLimitS}) {
    if (!std::isfinite(v)) return R::failure(path + ": non-finite value");
  }
  if (s.goal.radius <= 0.0) return R::failure(path + ": goal radius must be > 0");
  if (s.timeLimitS <= 0.0) return R::failure(path + ": time_limit_s must be > 0");
  return s;
}

Expected<LoadedScenario> loadScenarioWithMap(const std::string& path) {
  auto s = loadScenario(path);
  if (!s) return Expected<LoadedScenario>::failure(s.error());
  auto grid = loadMap(s->mapPath);
  if (!grid) return Expected<LoadedScenario>::failure(path + ": " + grid.error());
  return LoadedScenario{*s, std::move(grid).value()};
}

}  // namespace dtrrt::core
