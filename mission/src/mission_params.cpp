#include "mission_params.hpp"

#include <cmath>

namespace dtrrt::mission {

void bindParams(runtime::ParamBinder& b, MissionParams& p) {
  b.add("goal_x", p.goal_x, "Goal x (m)");
  b.add("goal_y", p.goal_y, "Goal y (m)");
  b.add("goal_theta", p.goal_theta, "Goal heading (rad), sent with the goal pose");
  b.add("goal_radius", p.goal_radius, "Goal region radius (m)");
  b.add("robot_file", p.robot_file, "Robot limits YAML (required)", "--robot");
  b.add("timeout_s", p.timeout_s, "Give up after this long (s)");
  b.add("send_goal", p.send_goal, "Send the goal (false: it comes from elsewhere, e.g. rviz2; only watch)");
  b.add("progress_period_s", p.progress_period_s, "Progress line period (s)");
  b.add("goal_repeat_s", p.goal_repeat_s, "Send the goal again this often (s, 0 = once)");
  b.add("goal_subscribers", p.goal_subscribers,
        "Send the goal once this many goal_pose readers (planners) are matched, or after 15 s");
  b.add("svg_file", p.svg_file, "Write the executed path over the final trees here", "--svg");
  b.add("summary_file", p.summary_file, "Write the JSON summary here", "--summary");
  b.add("frame_id", p.frame_id, "Map frame id");
  b.add("robot_topic", p.robot_topic,
        "nav_msgs/Odometry of the robot in the map frame, to judge arrival (the simulator's ground_truth)");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
}

Expected<void> validate(const MissionParams& p) {
  std::string out;
  auto need = [&out](bool ok, const char* what) {
    if (!ok) out += std::string(out.empty() ? "" : "; ") + what;
  };
  need(!p.robot_file.empty(),
       "robot_file is required (--robot FILE, robot.yaml format): the lower bound on travel time is computed "
       "for that robot");
  need(p.goal_radius > 0.0, "goal_radius must be > 0");
  need(p.timeout_s > 0.0, "timeout_s must be > 0");
  need(p.goal_subscribers >= 0, "goal_subscribers must be >= 0");
  need(p.progress_period_s > 0.0, "progress_period_s must be > 0");
  return failIfAny(out);
}

}  // namespace dtrrt::mission
