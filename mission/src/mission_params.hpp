#pragma once

#include "dtrrt/expected.hpp"
// Every parameter of the mission client, with its default, in one struct.
#include <string>

#include "dtrrt/runtime/param_binder.hpp"

namespace dtrrt::mission {

struct MissionParams {
  double goal_x = 0.0;
  double goal_y = 0.0;
  double goal_theta = 0.0;
  double goal_radius = 0.5;  // must match the planner's goal radius
  std::string robot_file;    // robot limits for the lower bound, required
  double timeout_s = 120.0;  // give up after this long without reaching the goal
  bool send_goal = true;     // false: the goal comes from elsewhere (rviz2, a test); only watch for arrival
  double progress_period_s = 1.0;
  double goal_repeat_s =
      0.0;  // > 0: send the goal again this often (transient-local already covers restarts)
  int goal_subscribers =
      1;                 // wait (up to 15 s) until this many goal_pose readers are matched: they are volatile
  std::string svg_file;  // executed path over the final trees
  std::string summary_file;  // JSON summary
  std::string frame_id = "map";
  // Where the robot really is, in the map frame, to judge arrival: the simulator's truth. (Against a real
  // robot: a localization's odometry-typed output, or leave the judging to the robot's own tools.)
  std::string robot_topic = "ground_truth";
  std::string log_level = "info";
};

void bindParams(runtime::ParamBinder& binder, MissionParams& p);
Expected<void> validate(const MissionParams& p);

}  // namespace dtrrt::mission
