#pragma once
// Every parameter of the onboard controller, with its default, in one struct.
#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/param_binder.hpp"

namespace dtrrt::controller {

struct ControllerNodeParams {
  std::string robot_file;  // robot limits (robot.yaml format), required
  // 50 Hz: a 20 ms step of the braking ramp changes v by 12 mm/s at 0.6 m/s^2, well inside what a base's
  // own limiter smooths, and 25 commands inside a base's 0.5 s cmd_vel_timeout.
  double rate_hz = 50.0;
  double status_rate_hz = 10.0;
  // cmd_vel as the base reads it: Twist (TurtleBot 3/4 on Humble, Nav2 up to Jazzy) or TwistStamped
  // (ros2_control's diff_drive_controller, Jazzy robots, Nav2 Kilted).
  std::string cmd_vel_topic = "cmd_vel";
  bool cmd_vel_stamped = false;
  bool cmd_vel_zero_stamp = false;  // stamp 0: the base uses its arrival time (a robot whose clock is off)
  std::string base_frame = "base_link";
  std::string odom_frame = "odom";
  std::string tracking_frame = "map";  // the planner's frame; "odom" tracks on odometry alone
  std::string odom_topic = "odom";
  std::string scan_topic = "scan";
  double stale_period_s = 1.0;  // brake when no trajectory arrived for this long (also the DDS deadline)
  double liveliness_lease_s = 0.5;
  double max_position_jump = 1.0;  // m: refuse a trajectory that starts this far from the robot
  double max_clock_skew_s = 0.1;   // s: refuse trajectories timed on a clock further than this from ours
  double odom_timeout_s = 0.25;    // s: brake when odometry is older
  double scan_timeout_s = 0.5;     // s: protective stop when the scan is older (collision monitor on)
  bool collision_monitor = true;   // brake when the laser sees something in the stop zone
  double monitor_margin_m = 0.05;
  double max_frame_jump_m = 0.5;     // a map -> odom change this large is a relocalisation: brake to rest
  double base_mismatch_v = 0.25;     // m/s between command and odometry ...
  double base_mismatch_omega = 0.5;  // ... or rad/s ...
  double base_mismatch_s = 1.0;      // ... for this long: the base does not follow, stop commanding
  double kx = 1.0, ky = 1.5, ktheta = 2.0;
  double clock_offset_s = 0.0;  // s added to this process's clock (a robot whose clock disagrees)
  // Another robots' bodies (a fleet in one world): predicted at their velocities by the collision monitor.
  std::string fleet_topic;
  std::string log_level = "info";
  std::string summary_file;  // written on exit (JSON): tracking error, cmd_vel period, latency
};

void bindParams(runtime::ParamBinder& binder, ControllerNodeParams& p);
Expected<void> validate(const ControllerNodeParams& p);

}  // namespace dtrrt::controller
