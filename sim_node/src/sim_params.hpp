#pragma once
// Every parameter of the simulator, with its default, in one struct; the world is described in its own file.
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/param_binder.hpp"
#include "world.hpp"

namespace dtrrt::sim {

struct SimParams {
  std::string world_file;  // world YAML: map, optional extra_map, obstacles (required)
  std::string robot_file;  // robot limits (robot.yaml format), required: the base's own limiter
  double rate_hz = 100.0;  // dynamics rate
  double odom_rate_hz = 50.0;
  double scan_rate_hz = 10.0;
  double status_rate_hz = 10.0;
  double start_x = 1.0;
  double start_y = 1.0;
  double start_theta = 0.0;
  int scan_beams = 360;
  double scan_fov_deg = 360.0;
  double scan_range_max = 8.0;
  double scan_range_min = 0.05;
  // The base: cmd_vel as a ros2_control or TurtleBot base takes it, and a real base's imperfections.
  std::string cmd_vel_topic = "cmd_vel";
  bool cmd_vel_stamped = false;  // read geometry_msgs/TwistStamped instead of Twist
  double cmd_vel_timeout_s =
      0.5;                     // brake when no command came for this long (diff_drive_controller's default)
  double base_delay_s = 0.02;  // command to effect
  double base_lag_s = 0.05;    // first-order time constant of the wheel speeds
  double wheel_separation_m = 0.4;
  double left_wheel_scale_error = 0.01;  // encoder scale errors: odometry drifts
  double right_wheel_scale_error = -0.005;
  double encoder_noise = 0.005;  // std dev of each wheel increment, as a fraction of it
  int seed = 1;
  bool ideal_base = false;              // no delay, no lag, exact odometry (the paper's benchmarks)
  double clock_offset_s = 0.0;          // s added to this process's clock (a robot whose clock disagrees)
  double drop_obstacle_distance = 1.5;  // m ahead of the robot (centre to the obstacle's edge), on SIGUSR1
  double drop_obstacle_radius = 0.3;
  std::string frame_id = "map";
  std::string child_frame_id = "base_link";
  std::string odom_frame_id = "odom";    // odometry's frame, the parent of base_link in tf
  std::string laser_frame_id = "laser";  // the scan's frame, at the robot's centre (tf_static)
  std::string log_level = "info";
  std::string summary_file;  // written on exit: collisions, min clearance, distance travelled (JSON)
  // A world shared with other robots' simulators: each publishes its body on this topic (absolute, e.g.
  // /fleet/bodies, so outside the robots' namespaces) and sees the others'. Empty: a world of its own.
  std::string fleet_topic;
  double fleet_rate_hz = 50.0;
};

void bindParams(runtime::ParamBinder& binder, SimParams& p);
Expected<void> validate(const SimParams& p);

/// The world file: `map` (map_server YAML, relative to the world file), optional `extra_map` (a second map
/// whose obstacles are added), and `obstacles`: a list of {name, circle: r | box: [w, h], at: [x, y] or
/// path: [[x, y], ...], speed}.
struct WorldDescription {
  std::string mapPath;
  std::string extraMapPath;
  std::vector<Shape> shapes;
};
Expected<WorldDescription> loadWorldDescription(const std::string& path);

}  // namespace dtrrt::sim
