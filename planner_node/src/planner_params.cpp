#include "planner_params.hpp"

namespace dtrrt::planner {

void bindParams(services::ParamBinder& b, PlannerNodeParams& p) {
  b.add("robot_file", p.robot_file, "Robot limits YAML", "--robot");
  b.add("planner_file", p.planner_file, "DT-RRT parameters YAML", "--planner-params");
  b.add("cycle_hz", p.cycle_hz, "Control-cycle rate of Algorithm II (Hz)");
  b.add("plan_fraction", p.plan_fraction, "Share of each cycle spent planning");
  b.add("trees_rate_hz", p.trees_rate_hz, "Rate of the trees topic (Hz)");
  b.add("trees_max_edge_points", p.trees_max_edge_points, "Edge points per trees message at most");
  b.add("deadline_s", p.deadline_s, "Offered deadline of the trajectory topic (s)");
  b.add("liveliness_lease_s", p.liveliness_lease_s, "Offered liveliness lease of the trajectory topic (s)");
  b.add("max_feedback_age_s", p.max_feedback_age_s, "Ignore odometry older than this (s)");
  b.add("pose_topic", p.pose_topic, "Localization pose topic (empty: odometry only)");
  b.add("pose_alias_topic", p.pose_alias_topic,
        "Also read this pose topic while pose_topic is silent (Nav2 AMCL's amcl_pose; empty: none)");
  b.add("frame_id", p.frame_id, "Map frame id");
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
        "Localization error that moves the trees (m)");
  b.add("exec.at_rest_v", p.exec.at_rest_v, "Speed under which the robot counts as at rest");
  b.add("exec.goal_radius", p.exec.goal_radius, "Goal region radius (m)", "--goal-radius");
  b.add("exec.turn_margin", p.exec.turn_margin,
        "Share of the turn-rate and angular acceleration limits planned with");
  b.add("exec.accel_margin", p.exec.accel_margin, "Share of the linear acceleration limit planned with");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
}

Expected<void> validate(const PlannerNodeParams& p) {
  std::string out;
  auto need = [&out](bool ok, const char* what) {
    if (!ok) out += std::string(out.empty() ? "" : "; ") + what;
  };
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

}  // namespace dtrrt::planner
