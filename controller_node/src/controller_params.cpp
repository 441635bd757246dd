#include "controller_params.hpp"

#include <cmath>

namespace dtrrt::controller {

void bindParams(runtime::ParamBinder& b, ControllerNodeParams& p) {
  b.add("robot_file", p.robot_file, "Robot limits YAML (required)", "--robot");
  b.add("rate_hz", p.rate_hz, "Control rate: cmd_vel goes out this often (Hz)");
  b.add("status_rate_hz", p.status_rate_hz, "controller_status rate (Hz)");
  b.add("cmd_vel_topic", p.cmd_vel_topic, "Velocity command topic (e.g. /diff_drive_controller/cmd_vel)");
  b.add("cmd_vel_stamped", p.cmd_vel_stamped, "Send geometry_msgs/TwistStamped instead of Twist");
  b.add("cmd_vel_zero_stamp", p.cmd_vel_zero_stamp,
        "Stamp TwistStamped with 0 (the base then uses its arrival time): for a robot whose clock is off");
  b.add("base_frame", p.base_frame, "The robot's frame (odometry's child frame, the commands' frame)");
  b.add("odom_frame", p.odom_frame, "Odometry's frame (tf: tracking_frame -> odom_frame from localization)");
  b.add("tracking_frame", p.tracking_frame, "The trajectories' frame (map; odom tracks on odometry alone)");
  b.add("odom_topic", p.odom_topic, "Odometry topic (nav_msgs/Odometry from the base)");
  b.add("scan_topic", p.scan_topic, "Laser scan topic (sensor_msgs/LaserScan) for the collision monitor");
  b.add("stale_period_s", p.stale_period_s, "Brake when no trajectory arrived for this long (s)");
  b.add("liveliness_lease_s", p.liveliness_lease_s, "Planner liveliness lease (s)");
  b.add("max_position_jump", p.max_position_jump, "Refuse trajectories starting this far away (m)");
  b.add("max_clock_skew_s", p.max_clock_skew_s,
        "Refuse trajectories whose stamps are further than this from the robot's clock (s)");
  b.add("odom_timeout_s", p.odom_timeout_s, "Brake when the odometry is older than this (s)");
  b.add("scan_timeout_s", p.scan_timeout_s,
        "With the collision monitor on, a scan older than this is a protective stop (s)");
  b.add("collision_monitor", p.collision_monitor, "Brake when the laser sees something in the stop zone");
  b.add("monitor_margin_m", p.monitor_margin_m, "Collision monitor margin around the robot (m)");
  b.add("max_frame_jump_m", p.max_frame_jump_m,
        "A change of map -> odom that moves the robot this far is a relocalisation: brake to rest (m)");
  b.add("base_mismatch_v", p.base_mismatch_v, "Odometry this far from the command (m/s) ...");
  b.add("base_mismatch_omega", p.base_mismatch_omega, "... or this far (rad/s) ...");
  b.add("base_mismatch_s", p.base_mismatch_s,
        "... for this long (s): the base does not follow its commands, and none is sent");
  b.add("kx", p.kx, "Kanayama gain kx");
  b.add("ky", p.ky, "Kanayama gain ky");
  b.add("ktheta", p.ktheta, "Kanayama gain ktheta");
  b.add("clock_offset_s", p.clock_offset_s,
        "Offset this robot's clock by this much (s), as an unsynchronised robot");
  b.add("fleet_topic", p.fleet_topic,
        "Other robots' bodies on this absolute topic (e.g. /fleet/bodies), for the collision monitor; empty: "
        "none");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
  b.add("summary_file", p.summary_file, "Write a JSON summary here on exit");
}

Expected<void> validate(const ControllerNodeParams& p) {
  std::string out;
  auto need = [&out](bool ok, const char* what) {
    if (!ok) out += std::string(out.empty() ? "" : "; ") + what;
  };
  need(!p.robot_file.empty(),
       "robot_file is required (--robot FILE, robot.yaml format): commands stay within its limits");
  need(p.rate_hz >= 5.0 && p.rate_hz <= 1000.0, "rate_hz must be in [5, 1000]");
  need(p.status_rate_hz > 0.0 && p.status_rate_hz <= p.rate_hz, "status_rate_hz must be in (0, rate_hz]");
  need(!p.cmd_vel_topic.empty(), "cmd_vel_topic must not be empty");
  need(!p.base_frame.empty() && !p.odom_frame.empty() && !p.tracking_frame.empty(),
       "frames must not be empty");
  need(p.stale_period_s > 0.0, "stale_period_s must be > 0");
  need(p.liveliness_lease_s > 0.0, "liveliness_lease_s must be > 0");
  need(p.max_position_jump > 0.0, "max_position_jump must be > 0");
  need(p.max_clock_skew_s > 0.0 && p.max_clock_skew_s <= 10.0, "max_clock_skew_s must be in (0, 10]");
  need(p.odom_timeout_s > 0.0 && p.odom_timeout_s <= 10.0, "odom_timeout_s must be in (0, 10]");
  need(p.scan_timeout_s > 0.0 && p.scan_timeout_s <= 10.0, "scan_timeout_s must be in (0, 10]");
  need(p.monitor_margin_m >= 0.0 && p.monitor_margin_m <= 1.0, "monitor_margin_m must be in [0, 1]");
  need(p.max_frame_jump_m > 0.0, "max_frame_jump_m must be > 0");
  need(p.base_mismatch_v > 0.0 && p.base_mismatch_omega > 0.0 && p.base_mismatch_s > 0.0,
       "base_mismatch_v, base_mismatch_omega and base_mismatch_s must be > 0");
  need(std::isfinite(p.clock_offset_s) && std::abs(p.clock_offset_s) <= 3600.0,
       "clock_offset_s must be within +-3600 s");
  need(p.fleet_topic.empty() || p.fleet_topic.front() == '/',
       "fleet_topic must be absolute (start with '/')");
  return failIfAny(out);
}

}  // namespace dtrrt::controller
