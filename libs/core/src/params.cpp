#include "dtrrt/core/params.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace dtrrt::core {
namespace {

bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}

// Reads root[key] into out when present; returns an error message on a bad value.
template <typename T>
std::string readKey(const YAML::Node& root, const char* key, T& out) {
  const YAML::Node n = root[key];
  if (!n) return {};
  try {
    out = n.as<T>();
  } catch (const std::exception&) {
    return std::string("bad value for '") + key + "'";
  }
  return {};
}

Expected<YAML::Node> loadYaml(const std::string& path) {
  try {
    if (!std::filesystem::exists(path)) return Expected<YAML::Node>::failure("file not found: " + path);
    YAML::Node n = YAML::LoadFile(path);
    if (!n.IsMap()) return Expected<YAML::Node>::failure(path + ": expected a YAML mapping");
    return n;
  } catch (const std::exception& e) {
    return Expected<YAML::Node>::failure(path + " is not valid YAML: " + e.what());
  }
}

}  // namespace

Expected<void> validate(const RobotLimits& l) {
  if (!positive(l.radius)) return Error{"radius must be > 0"};
  if (!positive(l.maxV)) return Error{"max_linear_velocity must be > 0"};
  if (!positive(l.maxOmega)) return Error{"max_angular_velocity must be > 0"};
  if (!positive(l.maxAccel)) return Error{"max_linear_acceleration must be > 0"};
  if (!positive(l.maxAlpha)) return Error{"max_angular_acceleration must be > 0"};
  return {};
}

Expected<void> PlannerParams::validate() const {
  if (!positive(controlCycle) || controlCycle > 1.0) return Error{"control_cycle must be in (0, 1] s"};
  if (!positive(extendRadius)) return Error{"extend_radius must be > 0"};
  if (!(std::isfinite(reconnectRadius) && reconnectRadius >= 0.0))
    return Error{"reconnect_radius must be >= 0"};
  if (!positive(stepLength)) return Error{"step_length must be > 0"};
  if (!(goalBias >= 0.0 && goalBias <= 1.0)) return Error{"goal_bias must be in [0, 1]"};
  if (!(goalFocusBias >= 0.0 && goalFocusBias + goalBias <= 1.0))
    return Error{"goal_focus_bias + goal_bias must be <= 1"};
  if (!(bridgeBias >= 0.0 && pathBias >= 0.0 && bridgeBias + pathBias + goalBias + goalFocusBias <= 1.0)) {
    return Error{"goal_bias + goal_focus_bias + bridge_bias + path_bias must be <= 1"};
  }
  if (!positive(pathSigma)) return Error{"path_sigma must be > 0"};
  if (!positive(bridgeSigma)) return Error{"bridge_sigma must be > 0"};
  if (!(stopNodeProbability >= 0.0 && stopNodeProbability <= 1.0))
    return Error{"stop_node_probability must be in [0, 1]"};
  if (!(std::isfinite(tightClearance) && tightClearance >= 0.0)) return Error{"tight_clearance must be >= 0"};
  if (!(std::isfinite(goalConnectRadius) && goalConnectRadius >= 0.0))
    return Error{"goal_connect_radius must be >= 0"};
  if (!positive(segmentLength)) return Error{"segment_length must be > 0"};
  if (!positive(maxEdgeDuration)) return Error{"max_edge_duration must be > 0"};
  if (maxParentCandidates < 1) return Error{"max_parent_candidates must be >= 1"};
  if (exploreParentCandidates < 1) return Error{"explore_parent_candidates must be >= 1"};
  if (refineWindow < 0 || refineWindow > 64) return Error{"refine_window must be in [0, 64]"};
  const ControllerGains& g = gains;
  if (!positive(g.k1) || !positive(g.k2) || !positive(g.k3))
    return Error{"Aicardi gains k1, k2, k3 must be > 0"};
  if (!positive(g.kx) || !positive(g.ky) || !positive(g.ktheta))
    return Error{"Kanayama gains kx, ky, ktheta must be > 0"};
  return {};
}

Expected<RobotLimits> loadRobotLimits(const std::string& yamlPath) {
  auto root = loadYaml(yamlPath);
  if (!root) return Expected<RobotLimits>::failure(root.error());
  RobotLimits l;
  double omegaDeg = l.maxOmega * 180.0 / kPi;
  double alphaDeg = l.maxAlpha * 180.0 / kPi;
  for (const std::string& err :
       {readKey(*root, "name", l.name), readKey(*root, "radius", l.radius),
        readKey(*root, "max_linear_velocity", l.maxV), readKey(*root, "max_angular_velocity", omegaDeg),
        readKey(*root, "max_linear_acceleration", l.maxAccel),
        readKey(*root, "max_angular_acceleration", alphaDeg)}) {
    if (!err.empty()) return Expected<RobotLimits>::failure(yamlPath + ": " + err);
  }
  l.maxOmega = degToRad(omegaDeg);
  l.maxAlpha = degToRad(alphaDeg);
  if (auto err = validate(l); !err) return Expected<RobotLimits>::failure(yamlPath + ": " + err.error());
  return l;
}

Expected<PlannerParams> loadPlannerParams(const std::string& yamlPath) {
  auto file = loadYaml(yamlPath);
  if (!file) return Expected<PlannerParams>::failure(file.error());
  const YAML::Node root = (*file)["planner"] ? (*file)["planner"] : *file;
  PlannerParams p;
  ControllerGains& g = p.gains;
  std::set<std::string> known;  // every key read below
  auto read = [&root, &known](const char* key, auto& out) {
    known.insert(key);
    return readKey(root, key, out);
  };
  std::string factor =
      g.aicardiFactor == AicardiFactor::SinOverGamma ? "sin_over_gamma" : "sin_cos_over_gamma";
  for (const std::string& err : {read("control_cycle", p.controlCycle),
                                 read("extend_radius", p.extendRadius),
                                 read("reconnect_radius", p.reconnectRadius),
                                 read("step_length", p.stepLength),
                                 read("goal_bias", p.goalBias),
                                 read("goal_focus_bias", p.goalFocusBias),
                                 read("stop_node_probability", p.stopNodeProbability),
                                 read("tight_clearance", p.tightClearance),
                                 read("goal_connect_radius", p.goalConnectRadius),
                                 read("segment_length", p.segmentLength),
                                 read("max_edge_duration", p.maxEdgeDuration),
                                 read("max_parent_candidates", p.maxParentCandidates),
                                 read("explore_parent_candidates", p.exploreParentCandidates),
                                 read("stop_fallback", p.stopFallback),
                                 read("reconnect_cascade", p.reconnectCascade),
                                 read("turn_in_place_above", p.turnInPlaceAbove),
                                 read("prune_tolerance", p.pruneTolerance),
                                 read("extend_to_obstacle", p.extendToObstacle),
                                 read("bridge_bias", p.bridgeBias),
                                 read("bridge_sigma", p.bridgeSigma),
                                 read("path_bias", p.pathBias),
                                 read("path_sigma", p.pathSigma),
                                 read("snap_workspace_to_state", p.snapWorkspaceToState),
                                 read("max_reconnect_neighbours", p.maxReconnectNeighbours),
                                 read("refine_window", p.refineWindow),
                                 read("k1", g.k1),
                                 read("k2", g.k2),
                                 read("k3", g.k3),
                                 read("kx", g.kx),
                                 read("ky", g.ky),
                                 read("ktheta", g.ktheta),
                                 read("aicardi_factor", factor)}) {
    if (!err.empty()) return Expected<PlannerParams>::failure(yamlPath + ": " + err);
  }
  // A misspelled key must not fall back to a default without a word. A robot file may serve as the planner
  // file: its own keys are not planner keys, but they are not mistakes either.
  static const std::set<std::string> kRobotKeys{"name",
                                                "radius",
                                                "max_linear_velocity",
                                                "max_angular_velocity",
                                                "max_linear_acceleration",
                                                "max_angular_acceleration"};
  const bool section = static_cast<bool>((*file)["planner"]);
  if (root.IsMap()) {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (known.count(key) || (!section && kRobotKeys.count(key))) continue;
      return Expected<PlannerParams>::failure(yamlPath + ": unknown planner key '" + key + "'");
    }
  }
  if (factor == "sin_over_gamma") {
    g.aicardiFactor = AicardiFactor::SinOverGamma;
  } else if (factor == "sin_cos_over_gamma") {
    g.aicardiFactor = AicardiFactor::SinCosOverGamma;
  } else {
    return Expected<PlannerParams>::failure(yamlPath +
                                            ": aicardi_factor must be sin_over_gamma or sin_cos_over_gamma");
  }
  if (auto err = p.validate(); !err) return Expected<PlannerParams>::failure(yamlPath + ": " + err.error());
  return p;
}

}  // namespace dtrrt::core
