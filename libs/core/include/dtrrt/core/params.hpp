#pragma once
// Planner parameters (one struct, defaults in class) and the YAML readers for them and the robot.
#include <cstdint>
#include <string>

#include "dtrrt/core/types.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::core {

/// Which factor multiplies (gamma + k3*delta) in the Aicardi controller's omega.
enum class AicardiFactor {
  SinCosOverGamma,  ///< De Luca et al.'s original sin(g)cos(g)/g: the default (see README: it converges)
  SinOverGamma,     ///< as printed in the DT-RRT paper
};

struct ControllerGains {
  double k1 = 0.8;      ///< Aicardi: v = k1 rho cos(gamma)
  double k2 = 2.0;      ///< Aicardi: omega = k2 gamma + ...
  double k3 = 1.0;      ///< Aicardi: heading term
  double kx = 1.0;      ///< Kanayama
  double ky = 1.5;      ///< Kanayama
  double ktheta = 2.0;  ///< Kanayama
  AicardiFactor aicardiFactor = AicardiFactor::SinCosOverGamma;
};

struct PlannerParams {
  double controlCycle = 0.1;     ///< t_cycle (s): one trajectory point per cycle
  double extendRadius = 0.5;     ///< E_r (m): a state node must end this close to its workspace node
  double reconnectRadius = 1.5;  ///< B_r (m): ReConnectTrees neighbourhood (paper 0.5; larger = better paths)
  double stepLength = 1.5;       ///< ExtendWorkspace step (m)
  double goalBias = 0.05;        ///< probability that RandomSample returns the goal
  double goalFocusBias = 0.1;    ///< after a solution: probability of sampling the informed ellipse
  double stopNodeProbability = 0.1;  ///< ExtendWorkspace: chance of a stop node where there is room
  double tightClearance = 0.25;  ///< m beyond the radius under which new nodes are stop nodes (tight spots)
  double goalConnectRadius =
      6.0;                        ///< after adding a node, try an edge straight to the goal within this range
  double segmentLength = 1.0;     ///< BranchingTree segments the root edges into pieces this long (m)
  double maxEdgeDuration = 30.0;  ///< s; edges are simulated at most this long
  int maxParentCandidates = 64;   ///< FindParentState: ancestors tried at most (depth cap)
  int exploreParentCandidates = 16;  ///< the same cap before the first solution (reach the goal first)
  bool stopFallback = true;          ///< FindParentState: retry a failed move extension as a stop node
  std::size_t reconnectCascade =
      16;                    ///< ReConnectTrees: improved neighbours that reconnect their own (0 = paper)
  double bridgeBias = 0.1;   ///< probability of a bridge-test sample (narrow passages)
  double bridgeSigma = 0.6;  ///< m, spread of the bridge test's second point
  std::size_t maxReconnectNeighbours =
      24;                            ///< ReConnectTrees tries at most this many nearest nodes within B_r
  bool snapWorkspaceToState = true;  ///< put Q_new where its state edge ended (nearest search sees the robot)
  double pathBias = 0.6;             ///< after a solution: probability of sampling near the best trajectory
  double pathSigma = 1.0;            ///< m, spread of those samples
  bool extendToObstacle = true;  ///< ExtendWorkspace keeps the free part of a blocked step (else rejects it)
  double pruneTolerance = 0.1;   ///< m: edge pruning assumes an edge ends at most this short of its target
  double turnInPlaceAbove =
      0.5;  ///< rad: a stop start turns on the spot until the heading error is below this
  /// After a solution, each iteration also re-solves one node of the best branch: edges from its state to
  /// the next refineWindow workspace nodes of the branch (shortcuts), kept where they arrive sooner (0 =
  /// off).
  int refineWindow = 12;
  ControllerGains gains;

  /// Empty string when usable, else the first bad field.
  Expected<void> validate() const;
};

/// Reads the robot file (robot.yaml format: angular values in DEGREES there, SI/radians here).
Expected<RobotLimits> loadRobotLimits(const std::string& yamlPath);
/// Reads optional planner keys (same names as the fields, snake_case, angles none) from a YAML file;
/// missing keys keep their defaults. Accepts the robot file too (planner keys may sit in it under
/// `planner:`).
Expected<PlannerParams> loadPlannerParams(const std::string& yamlPath);
Expected<void> validate(const RobotLimits& limits);

}  // namespace dtrrt::core
