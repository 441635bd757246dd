#include "sim_params.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

namespace dtrrt::sim {

void bindParams(runtime::ParamBinder& b, SimParams& p) {
  b.add("world_file", p.world_file, "World YAML (map, extra_map, obstacles)", "--world");
  b.add("robot_file", p.robot_file, "Robot limits YAML (required)", "--robot");
  b.add("rate_hz", p.rate_hz, "Simulation and control rate (Hz)");
  b.add("odom_rate_hz", p.odom_rate_hz, "Odometry rate (Hz)");
  b.add("scan_rate_hz", p.scan_rate_hz, "Laser scan rate (Hz)");
  b.add("status_rate_hz", p.status_rate_hz, "Status rate (Hz)");
  b.add("start_x", p.start_x, "Start x (m)");
  b.add("start_y", p.start_y, "Start y (m)");
  b.add("start_theta", p.start_theta, "Start heading (rad)");
  b.add("scan_beams", p.scan_beams, "Laser beams per scan");
  b.add("scan_fov_deg", p.scan_fov_deg, "Laser field of view (deg)");
  b.add("scan_range_max", p.scan_range_max, "Laser maximum range (m)");
  b.add("scan_range_min", p.scan_range_min, "Laser minimum range (m)");
  b.add("cmd_vel_topic", p.cmd_vel_topic, "Velocity command topic the base reads");
  b.add("cmd_vel_stamped", p.cmd_vel_stamped, "Read geometry_msgs/TwistStamped instead of Twist");
  b.add("cmd_vel_timeout_s", p.cmd_vel_timeout_s, "Brake when no command came for this long (s)");
  b.add("base_delay_s", p.base_delay_s, "Delay from a command's arrival to its effect (s)");
  b.add("base_lag_s", p.base_lag_s, "First-order time constant of the wheel speeds (s)");
  b.add("wheel_separation_m", p.wheel_separation_m, "Distance between the wheels (m)");
  b.add("left_wheel_scale_error", p.left_wheel_scale_error,
        "Left encoder scale error (0.01: reads 1 % long)");
  b.add("right_wheel_scale_error", p.right_wheel_scale_error, "Right encoder scale error");
  b.add("encoder_noise", p.encoder_noise, "Std dev of each wheel increment, as a fraction of it");
  b.add("seed", p.seed, "Seed of the encoder noise");
  b.add("ideal_base", p.ideal_base, "No delay, no lag, exact odometry (the paper's benchmarks)");
  b.add("clock_offset_s", p.clock_offset_s,
        "Offset this robot's clock by this much (s), as an unsynchronised robot");
  b.add("drop_obstacle_distance", p.drop_obstacle_distance,
        "On SIGUSR1 drop a circle this far ahead of the robot (m, centre to edge)");
  b.add("drop_obstacle_radius", p.drop_obstacle_radius, "Radius of the circle dropped on SIGUSR1 (m)");
  b.add("frame_id", p.frame_id, "World frame id");
  b.add("child_frame_id", p.child_frame_id, "Robot frame id");
  b.add("odom_frame_id", p.odom_frame_id, "Odometry frame id (tf: odom -> robot)");
  b.add("laser_frame_id", p.laser_frame_id, "Laser frame id (tf_static: robot -> laser)");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
  b.add("summary_file", p.summary_file, "Write a JSON summary here on exit");
  b.add("fleet_topic", p.fleet_topic,
        "Share the world with other robots' simulators on this absolute topic (e.g. /fleet/bodies); empty: "
        "none");
  b.add("fleet_rate_hz", p.fleet_rate_hz, "How often this robot's body goes out on fleet_topic (Hz)");
}

Expected<void> validate(const SimParams& p) {
  std::string out;
  auto need = [&out](bool ok, const char* what) {
    if (!ok) out += std::string(out.empty() ? "" : "; ") + what;
  };
  need(!p.robot_file.empty(),
       "robot_file is required (--robot FILE, robot.yaml format): the simulated base limits itself to it");
  need(!p.world_file.empty(), "world_file is required (--world)");
  need(p.rate_hz >= 10.0 && p.rate_hz <= 2000.0, "rate_hz must be in [10, 2000]");
  need(p.odom_rate_hz > 0.0 && p.odom_rate_hz <= p.rate_hz, "odom_rate_hz must be in (0, rate_hz]");
  need(p.scan_rate_hz > 0.0 && p.scan_rate_hz <= p.rate_hz, "scan_rate_hz must be in (0, rate_hz]");
  need(p.status_rate_hz > 0.0 && p.status_rate_hz <= p.rate_hz, "status_rate_hz must be in (0, rate_hz]");
  need(p.fleet_rate_hz > 0.0 && p.fleet_rate_hz <= p.rate_hz, "fleet_rate_hz must be in (0, rate_hz]");
  need(p.fleet_topic.empty() || p.fleet_topic.front() == '/',
       "fleet_topic must be absolute (start with '/'), so that every robot's simulator uses the same topic");
  need(std::isfinite(p.start_x) && std::isfinite(p.start_y) && std::isfinite(p.start_theta),
       "start pose must be finite");
  need(p.scan_beams >= 1 && p.scan_beams <= 16384, "scan_beams must be in [1, 16384]");
  need(p.scan_fov_deg > 0.0 && p.scan_fov_deg <= 360.0, "scan_fov_deg must be in (0, 360]");
  need(p.scan_range_max > p.scan_range_min && p.scan_range_min >= 0.0, "scan ranges must be 0 <= min < max");
  need(!p.cmd_vel_topic.empty(), "cmd_vel_topic must not be empty");
  need(p.cmd_vel_timeout_s > 0.0, "cmd_vel_timeout_s must be > 0");
  need(p.base_delay_s >= 0.0 && p.base_delay_s <= 1.0, "base_delay_s must be in [0, 1]");
  need(p.base_lag_s > 0.0 && p.base_lag_s <= 2.0, "base_lag_s must be in (0, 2]");
  need(p.wheel_separation_m > 0.0, "wheel_separation_m must be > 0");
  need(std::abs(p.left_wheel_scale_error) < 0.5 && std::abs(p.right_wheel_scale_error) < 0.5,
       "wheel scale errors must be within +-0.5");
  need(p.encoder_noise >= 0.0 && p.encoder_noise < 0.5, "encoder_noise must be in [0, 0.5)");
  need(std::isfinite(p.clock_offset_s) && std::abs(p.clock_offset_s) <= 3600.0,
       "clock_offset_s must be within +-3600 s");
  need(p.drop_obstacle_distance > 0.0 && p.drop_obstacle_radius > 0.0,
       "drop_obstacle_distance and drop_obstacle_radius must be > 0");
  return failIfAny(out);
}

namespace {

Expected<core::Point2> readPoint(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != 2) return Expected<core::Point2>::failure(where + " must be [x, y]");
  const core::Point2 p{n[0].as<double>(), n[1].as<double>()};
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
    return Expected<core::Point2>::failure(where + " is not finite");
  }
  return p;
}

Expected<Shape> readShape(const YAML::Node& n, std::size_t index) {
  using R = Expected<Shape>;
  const std::string where = "obstacles[" + std::to_string(index) + "]";
  Shape s;
  s.name = n["name"] ? n["name"].as<std::string>() : where;
  if (n["circle"]) {
    s.kind = Shape::Kind::Circle;
    s.radius = n["circle"].as<double>();
    if (!(s.radius > 0.0)) return R::failure(where + ".circle must be a radius > 0");
  } else if (n["box"]) {
    s.kind = Shape::Kind::Box;
    auto size = readPoint(n["box"], where + ".box");
    if (!size) return R::failure(size.error());
    if (!(size->x > 0.0 && size->y > 0.0)) return R::failure(where + ".box sizes must be > 0");
    s.halfX = 0.5 * size->x;
    s.halfY = 0.5 * size->y;
  } else {
    return R::failure(where + " needs `circle: radius` or `box: [width, height]`");
  }
  if (n["at"]) {
    auto at = readPoint(n["at"], where + ".at");
    if (!at) return R::failure(at.error());
    s.path.push_back(*at);
  } else if (n["path"] && n["path"].IsSequence() && n["path"].size() >= 1) {
    for (std::size_t k = 0; k < n["path"].size(); ++k) {
      auto p = readPoint(n["path"][k], where + ".path[" + std::to_string(k) + "]");
      if (!p) return R::failure(p.error());
      s.path.push_back(*p);
    }
  } else {
    return R::failure(where + " needs `at: [x, y]` or `path: [[x, y], ...]`");
  }
  s.speed = n["speed"] ? n["speed"].as<double>() : 0.0;
  if (!(s.speed >= 0.0) || !std::isfinite(s.speed)) return R::failure(where + ".speed must be >= 0");
  return s;
}

}  // namespace

Expected<WorldDescription> loadWorldDescription(const std::string& path) {
  using R = Expected<WorldDescription>;
  try {
    if (!std::filesystem::exists(path)) return R::failure("world file " + path + " does not exist");
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) return R::failure("world file " + path + " is not a YAML mapping");
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    auto resolve = [&dir](const std::string& p) {
      return std::filesystem::path(p).is_absolute() ? p : (dir / p).string();
    };
    WorldDescription w;
    if (!root["map"]) return R::failure("world file " + path + ": `map` (a map_server YAML) is required");
    w.mapPath = resolve(root["map"].as<std::string>());
    if (root["extra_map"]) w.extraMapPath = resolve(root["extra_map"].as<std::string>());
    if (const YAML::Node obs = root["obstacles"]) {
      if (!obs.IsSequence()) return R::failure("world file " + path + ": `obstacles` must be a list");
      for (std::size_t i = 0; i < obs.size(); ++i) {
        auto shape = readShape(obs[i], i);
        if (!shape) return R::failure("world file " + path + ": " + shape.error());
        w.shapes.push_back(*shape);
      }
    }
    return w;
  } catch (const YAML::Exception& e) {
    return R::failure("world file " + path + ": " + e.what());
  }
}

}  // namespace dtrrt::sim
