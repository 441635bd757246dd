#include "planner_params.hpp"

namespace dtrrt::planner {

namespace {

// DT-RRT's parameters, one line per key, under "planner." (flags --planner-...): the same binder as every
// other parameter, so a misspelled key is an error that names it.
void bindPlannerParams(runtime::ParamBinder& b, core::PlannerParams& p, std::string& aicardiFactor) {
  b.add("planner.control_cycle", p.controlCycle, "t_cycle: one trajectory point per cycle (s)");
  b.add("planner.extend_radius", p.extendRadius,
        "E_r: a state node ends this close to its workspace node (m)");
  b.add("planner.reconnect_radius", p.reconnectRadius, "B_r: ReConnectTrees neighbourhood (m)");
  b.add("planner.step_length", p.stepLength, "ExtendWorkspace step (m)");
  b.add("planner.goal_bias", p.goalBias, "Probability of sampling the goal");
  b.add("planner.goal_focus_bias", p.goalFocusBias, "After a solution: probability of the informed ellipse");
  b.add("planner.stop_node_probability", p.stopNodeProbability, "Chance of a stop node where there is room");
  b.add("planner.tight_clearance", p.tightClearance, "Clearance under which new nodes are stop nodes (m)");
  b.add("planner.goal_connect_radius", p.goalConnectRadius, "Try an edge straight to the goal within (m)");
  b.add("planner.segment_length", p.segmentLength, "BranchingTree segment length (m)");
  b.add("planner.max_edge_duration", p.maxEdgeDuration, "Edges are simulated at most this long (s)");
  b.add("planner.max_parent_candidates", p.maxParentCandidates, "FindParentState: ancestors tried at most");
  b.add("planner.explore_parent_candidates", p.exploreParentCandidates,
        "The same, before the first solution");
  b.add("planner.stop_fallback", p.stopFallback, "Retry a failed move extension as a stop node");
  b.add("planner.reconnect_cascade", p.reconnectCascade, "Improved neighbours that reconnect their own");
  b.add("planner.bridge_bias", p.bridgeBias, "Probability of a bridge-test sample");
  b.add("planner.bridge_sigma", p.bridgeSigma, "Spread of the bridge test's second point (m)");
  b.add("planner.max_reconnect_neighbours", p.maxReconnectNeighbours, "ReConnectTrees tries at most");
  b.add("planner.refine_window", p.refineWindow, "Best-branch shortcuts: later nodes tried (0 = off)");
  b.add("planner.snap_workspace_to_state", p.snapWorkspaceToState, "Put Q_new where its state edge ended");
  b.add("planner.path_bias", p.pathBias,
        "After a solution: probability of sampling near the best trajectory");
  b.add("planner.path_sigma", p.pathSigma, "Spread of those samples (m)");
  b.add("planner.extend_to_obstacle", p.extendToObstacle, "Keep the free part of a blocked step");
  b.add("planner.prune_tolerance", p.pruneTolerance, "Edge pruning tolerance (m)");
  b.add("planner.turn_in_place_above", p.turnInPlaceAbove, "A stop start turns on the spot above (rad)");
  b.add("planner.k1", p.gains.k1, "Aicardi k1");
  b.add("planner.k2", p.gains.k2, "Aicardi k2");
  b.add("planner.k3", p.gains.k3, "Aicardi k3");
  b.add("planner.kx", p.gains.kx, "Kanayama kx");
  b.add("planner.ky", p.gains.ky, "Kanayama ky");
  b.add("planner.ktheta", p.gains.ktheta, "Kanayama ktheta");
  b.add("planner.aicardi_factor", aicardiFactor,
        "sin_cos_over_gamma (De Luca) or sin_over_gamma (the paper)");
}

}  // namespace

void bindParams(runtime::ParamBinder& b, PlannerNodeParams& p) {
  b.add("robot_file", p.robot_file, "Robot limits YAML (required)", "--robot");
  b.addSectionFile("--planner-params", "planner", p.planner_file, "DT-RRT parameters YAML");
  bindPlannerParams(b, p.planner, p.aicardi_factor);
  b.add("cycle_hz", p.cycle_hz, "Control-cycle rate of Algorithm II (Hz)");
  b.add("plan_fraction", p.plan_fraction, "Share of each cycle the trees grow (the growth budget)");
  b.add("trees_rate_hz", p.trees_rate_hz, "Rate of the trees topic (Hz)");
  b.add("trees_max_edge_points", p.trees_max_edge_points, "Edge points per trees message at most");
  b.add("deadline_s", p.deadline_s, "Offered deadline of the trajectory topic (s)");
  b.add("liveliness_lease_s", p.liveliness_lease_s, "Offered liveliness lease of the trajectory topic (s)");
  b.add("max_feedback_age_s", p.max_feedback_age_s, "Ignore odometry older than this (s)");
  b.add("pose_topic", p.pose_topic, "Localization pose topic (empty: odometry only)");
  b.add("pose_alias_topic", p.pose_alias_topic,
        "Also read this pose topic while pose_topic is silent (Nav2 AMCL's amcl_pose; empty: none)");
  b.add("frame_id", p.frame_id, "Map frame id");
  b.add("odom_frame", p.odom_frame,
        "Odometry's frame; tf frame_id -> odom_frame (from a localization) places the robot in frame_id");
  b.add("seed", p.seed, "Random seed of the planner");
  b.add("exec.max_correction_m", p.exec.max_correction_m,
        "A localization correction larger than this is a relocalisation: brake, plan from rest (m)");
  b.add("exec.max_correction_rad", p.exec.max_correction_rad, "The same for the heading (rad)");
  b.add("exec.lookahead_s", p.exec.lookahead_s,
        "Branch the trees this long before the robot reaches the root (s)");
  b.add("exec.start_delay_s", p.exec.start_delay_s, "A first trajectory starts this far ahead (s)");
  b.add("exec.initial_budget_s", p.exec.initial_budget_s,
        "From rest, wait this long for a full solution (s)");
  b.add("exec.no_path_after_s", p.exec.no_path_after_s, "Report no path after this long (s)");
  b.add("exec.translate_threshold_m", p.exec.translate_threshold_m,
        "A localization correction that jumps this far in one cycle moves the trees (m)");
  b.add("exec.translate_threshold_rad", p.exec.translate_threshold_rad, "The same for the heading (rad)");
  b.add("exec.at_rest_v", p.exec.at_rest_v, "Speed under which the robot counts as at rest");
  b.add("exec.goal_radius", p.exec.goal_radius, "Goal region radius (m)", "--goal-radius");
  b.add("exec.turn_margin", p.exec.turn_margin,
        "Share of the turn-rate and angular acceleration limits planned with");
  b.add("exec.accel_margin", p.exec.accel_margin, "Share of the linear acceleration limit planned with");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
}

Expected<void> validate(const PlannerNodeParams& p) {
  std::string out;
  auto need = [&out](bool ok, const std::string& what) {
    if (!ok) out += (out.empty() ? "" : "; ") + what;
  };
  need(!p.robot_file.empty(),
       "robot_file is required (--robot FILE, robot.yaml format): the planner plans for that robot's limits");
  need(p.aicardi_factor == "sin_cos_over_gamma" || p.aicardi_factor == "sin_over_gamma",
       "planner.aicardi_factor must be sin_cos_over_gamma or sin_over_gamma");
  if (auto planner = withAicardiFactor(p).validate(); !planner) need(false, "planner." + planner.error());
  need(p.cycle_hz > 0.0 && p.cycle_hz <= 200.0, "cycle_hz must be in (0, 200]");
  need(p.plan_fraction > 0.0 && p.plan_fraction < 1.0, "plan_fraction must be in (0, 1)");
  need(p.trees_rate_hz >= 0.0, "trees_rate_hz must be >= 0");
  need(p.trees_max_edge_points > 0, "trees_max_edge_points must be > 0");
  need(p.deadline_s > 1.0 / p.cycle_hz, "deadline_s must be longer than one cycle");
  need(p.liveliness_lease_s > 0.0, "liveliness_lease_s must be > 0");
  need(p.exec.lookahead_s > 0.0, "exec.lookahead_s must be > 0");
  need(p.exec.goal_radius > 0.0, "exec.goal_radius must be > 0");
  need(p.exec.turn_margin > 0.1 && p.exec.turn_margin <= 1.0, "exec.turn_margin must be in (0.1, 1]");
  need(p.exec.accel_margin > 0.1 && p.exec.accel_margin <= 1.0, "exec.accel_margin must be in (0.1, 1]");
  need(p.exec.start_delay_s >= 0.0, "exec.start_delay_s must be >= 0");
  return failIfAny(out);
}

core::PlannerParams withAicardiFactor(const PlannerNodeParams& p) {
  core::PlannerParams out = p.planner;
  out.gains.aicardiFactor = p.aicardi_factor == "sin_over_gamma" ? core::AicardiFactor::SinOverGamma
                                                                 : core::AicardiFactor::SinCosOverGamma;
  return out;
}

}  // namespace dtrrt::planner
