#include "sim_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "dtrrt/atomic_file.hpp"
#include "dtrrt/core/map_loader.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/eval/statistics.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "sim_adapter.hpp"

namespace dtrrt::sim {
namespace {

constexpr std::size_t kMaxOtherRobots = 64;  // a bound on what a flood of made-up names can cost

// A summary figure that stays a JSON number for an empty sample.
double quantile(const std::vector<double>& v, double p) {
  return v.empty() ? 0.0 : eval::percentile(v, p);
}

using runtime::wallSeconds;

/// The planner's map plus the obstacles of a second map (looked up by world position, so the two grids
/// may differ in size and resolution).
Expected<core::OccupancyGrid> loadWorldGrid(const WorldDescription& w) {
  auto base = core::loadMap(w.mapPath);
  if (!base) return base;
  if (w.extraMapPath.empty()) return base;
  auto extra = core::loadMap(w.extraMapPath);
  if (!extra) return Expected<core::OccupancyGrid>::failure("extra_map: " + extra.error());
  core::OccupancyGrid grid = std::move(base.value());
  for (int j = 0; j < grid.height; ++j) {
    for (int i = 0; i < grid.width; ++i) {
      const core::Point2 c = grid.cellCenter(i, j);
      int ei = 0, ej = 0;
      extra->worldToCell(c.x, c.y, ei, ej);
      if (extra->inBounds(ei, ej) && extra->at(ei, ej) >= 50) grid.at(i, j) = core::kOccupied;
    }
  }
  return grid;
}

}  // namespace

Expected<std::unique_ptr<SimNode>> SimNode::create(const SimParams& params,
                                                   const transport::TransportOptions& transport) {
  using R = Expected<std::unique_ptr<SimNode>>;
  auto loaded = core::loadRobotLimits(params.robot_file);
  if (!loaded) return R::failure(loaded.error());
  const core::RobotLimits limits = *loaded;
  auto description = loadWorldDescription(params.world_file);
  if (!description) return R::failure(description.error());
  auto grid = loadWorldGrid(*description);
  if (!grid) return R::failure("world map: " + grid.error());
  // The world's own walls are real: unknown cells of the map count as walls too.
  auto field = std::make_shared<core::DistanceField>(*grid);
  World world(field, description->shapes);
  std::unique_ptr<SimNode> node(new SimNode(params, limits, std::move(world)));
  if (auto err = node->connect(transport); !err) return R::failure(err.error());
  return node;
}

namespace {

BaseParams baseParams(const SimParams& p, const core::RobotLimits& limits) {
  BaseParams b;
  b.limits = limits;
  b.cmdTimeout = p.cmd_vel_timeout_s;
  b.delay = p.base_delay_s;
  b.lag = p.base_lag_s;
  b.wheelSeparation = p.wheel_separation_m;
  b.leftScaleError = p.left_wheel_scale_error;
  b.rightScaleError = p.right_wheel_scale_error;
  b.encoderNoise = p.encoder_noise;
  b.seed = static_cast<std::uint64_t>(p.seed);
  b.ideal = p.ideal_base;
  return b;
}

}  // namespace

SimNode::SimNode(SimParams params, core::RobotLimits limits, World world)
    : params_(std::move(params)),
      limits_(limits),
      world_(std::move(world)),
      base_(baseParams(params_, limits_), {params_.start_x, params_.start_y, params_.start_theta, 0.0, 0.0}) {
}

Expected<void> SimNode::connect(const transport::TransportOptions& transport) {
  auto participant = transport::Participant::create(transport);
  if (!participant) return Error{"DDS participant: " + participant.error()};
  participant_ = std::move(participant.value());
  auto odom = participant_->createPublisher<msgs::nav_msgs::Odometry>("odom", transport::QosProfile::kSensor);
  auto truth =
      participant_->createPublisher<msgs::nav_msgs::Odometry>("ground_truth", transport::QosProfile::kSensor);
  auto scan =
      participant_->createPublisher<msgs::sensor_msgs::LaserScan>("scan", transport::QosProfile::kSensor);
  auto status = participant_->createPublisher<msgs::dtrrt_msgs::SimStatus>("sim_status",
                                                                           transport::QosProfile::kSensor);
  // tf as ROS 2's broadcasters publish it: reliable and volatile, and tf_static transient-local.
  auto tf = participant_->createPublisher<msgs::tf2_msgs::TFMessage>("tf", transport::QosProfile::kCommand);
  auto tfStatic =
      participant_->createPublisher<msgs::tf2_msgs::TFMessage>("tf_static", transport::QosProfile::kMap);
  if (!odom || !truth || !scan || !status || !tf || !tfStatic) {
    return Error{"cannot create publishers: " + odom.error() + truth.error() + scan.error() + status.error() +
                 tf.error() + tfStatic.error()};
  }
  tfPub_ = std::move(tf.value());
  tfStaticPub_ = std::move(tfStatic.value());
  odomPub_ = std::move(odom.value());
  truthPub_ = std::move(truth.value());
  scanPub_ = std::move(scan.value());
  statusPub_ = std::move(status.value());

  if (auto err = connectCommands(); !err) return err;
  return params_.fleet_topic.empty() ? Expected<void>{} : connectFleet();
}

Expected<void> SimNode::connectCommands() {
  // Best effort reads any writer, reliable or not (a base with SystemDefaultsQoS on Fast DDS does the same).
  const auto qos = transport::QosProfile::kSensor;
  auto take = [this](const msgs::geometry_msgs::Twist& t, double stamp) {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    if (commands_.size() < 256) commands_.push_back({{t.linear.x, t.angular.z}, clock(), stamp});
  };
  if (params_.cmd_vel_stamped) {
    auto sub = participant_->createSubscriber<msgs::geometry_msgs::TwistStamped>(
        params_.cmd_vel_topic, qos,
        [take](const msgs::geometry_msgs::TwistStamped& m) { take(m.twist, toSeconds(m.header.stamp)); });
    if (!sub) return Error{"cannot subscribe to " + params_.cmd_vel_topic + ": " + sub.error()};
    twistStampedSub_ = std::move(sub.value());
  } else {
    auto sub = participant_->createSubscriber<msgs::geometry_msgs::Twist>(
        params_.cmd_vel_topic, qos, [take](const msgs::geometry_msgs::Twist& m) { take(m, -1.0); });
    if (!sub) return Error{"cannot subscribe to " + params_.cmd_vel_topic + ": " + sub.error()};
    twistSub_ = std::move(sub.value());
  }
  return {};
}

Expected<void> SimNode::connectFleet() {
  robotId_ = participant_->options().ns.empty() ? participant_->guid() : participant_->options().ns;
  // Best effort and volatile: only the latest body matters, and a lost one is replaced 20 ms later.
  auto pub = participant_->createPublisher<msgs::dtrrt_msgs::FleetBody>(params_.fleet_topic,
                                                                        transport::QosProfile::kSensor);
  if (!pub) return Error{"fleet: " + pub.error()};
  bodyPub_ = std::move(pub.value());
  auto sub = participant_->createSubscriber<msgs::dtrrt_msgs::FleetBody>(
      params_.fleet_topic, transport::QosProfile::kSensor, [this](const msgs::dtrrt_msgs::FleetBody& b) {
        if (b.robot == robotId_) return;
        const bool finite = std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.theta) &&
                            std::isfinite(b.v) && std::isfinite(b.omega) && std::isfinite(b.radius);
        // A NaN velocity would make every prediction NaN, and the monitor would never see that robot coming.
        if (!finite || b.radius <= 0.0 || b.radius > 10.0 || std::abs(b.v) > 10.0 ||
            std::abs(b.omega) > 10.0) {
          refusals_.note("fleet", "body of " + b.robot.substr(0, 64) +
                                      " is not finite or has a radius or velocity out of range");
          return;
        }
        std::lock_guard<std::mutex> lock(inboxMutex_);
        auto it = otherBodies_.find(b.robot);
        if (it == otherBodies_.end() && otherBodies_.size() >= kMaxOtherRobots) {
          refusals_.note("fleet", "more than " + std::to_string(kMaxOtherRobots) + " other robots; " +
                                      b.robot.substr(0, 64) + " is ignored");
          return;
        }
        otherBodies_[b.robot] = {b, clock()};
        otherBodiesChanged_ = true;
      });
  if (!sub) return Error{"fleet: " + sub.error()};
  bodySub_ = std::move(sub.value());
  spdlog::info("fleet: sharing the world on {} as '{}'", bodyPub_->topic(), robotId_);
  return {};
}

void SimNode::publishBody(double now) {
  const core::State& truth = base_.truth();
  msgs::dtrrt_msgs::FleetBody b;
  b.header.stamp = toStamp(now);
  b.header.frame_id = params_.frame_id;
  b.robot = robotId_;
  b.x = truth.x;
  b.y = truth.y;
  b.theta = truth.theta;
  b.v = truth.v;
  b.omega = truth.omega;
  b.radius = limits_.radius;
  if (auto st = bodyPub_->publish(b); !st) spdlog::warn("fleet body not sent: {}", st.error());
}

// The other robots stay where they were last heard of: a robot whose simulator stopped is still standing
// there.
void SimNode::takeOtherRobots() {
  std::vector<Shape> others;
  {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    if (!otherBodiesChanged_) return;
    lastBodiesTaken_ = clock();
    otherBodiesChanged_ = false;
    for (const auto& [name, heard] : otherBodies_) {
      const auto& b = heard.body;
      Shape s;
      s.kind = Shape::Kind::Circle;
      s.radius = b.radius;
      s.path = {{b.x, b.y}};
      s.name = name;
      others.push_back(std::move(s));
    }
  }
  if (others.size() != world_.otherRobots().size()) spdlog::info("fleet: {} other robots", others.size());
  world_.setOtherRobots(std::move(others));
}

void SimNode::takeCommands(double now) {
  std::vector<Command> in;
  {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    in.swap(commands_);
  }
  for (const Command& c : in) {
    if (auto ok = base_.command(c.cmd, c.arrival, c.stamp); !ok)
      refusals_.note(params_.cmd_vel_topic, ok.error());
  }
  (void)now;
}

void SimNode::dropObstacleAhead() {
  const core::State& truth = base_.truth();
  Shape s;
  s.kind = Shape::Kind::Circle;
  s.radius = params_.drop_obstacle_radius;
  const double d = params_.drop_obstacle_distance + s.radius;
  s.path = {{truth.x + d * std::cos(truth.theta), truth.y + d * std::sin(truth.theta)}};
  s.name = "dropped " + std::to_string(dropsSeen_);
  spdlog::info("dropped a circle of radius {:.2f} m at ({:.2f}, {:.2f}), {:.2f} m ahead of the robot",
               s.radius, s.path[0].x, s.path[0].y, params_.drop_obstacle_distance);
  world_.addShape(std::move(s));
}

void SimNode::step(double now, double dt) {
  for (const auto n = runtime::userSignalCount(); dropsSeen_ < n;) {
    ++dropsSeen_;
    dropObstacleAhead();
  }
  takeCommands(now);
  takeOtherRobots();
  const core::State before = base_.truth();
  base_.step(now, dt);
  if (!base_.notice.empty()) {
    spdlog::info("base: {}", base_.notice);
    base_.notice.clear();
  }
  const core::State& truth = base_.truth();
  distance_ += std::hypot(truth.x - before.x, truth.y - before.y);
  const double clearance = world_.clearance({truth.x, truth.y}, now - simStart_) - limits_.radius;
  minClearance_ = std::min(minClearance_, clearance);
  const bool colliding = clearance < 0.0;
  if (colliding && !inCollision_) {
    ++collisions_;
    spdlog::error("COLLISION #{} at ({:.2f}, {:.2f}), penetration {:.3f} m", collisions_, truth.x, truth.y,
                  -clearance);
  }
  inCollision_ = colliding;
}

void SimNode::publishScan(double now) {
  const core::State& truth = base_.truth();
  msgs::sensor_msgs::LaserScan scan;
  scan.header.stamp = toStamp(now);
  scan.header.frame_id = params_.laser_frame_id;
  const double fov = params_.scan_fov_deg * core::kPi / 180.0;
  const int n = params_.scan_beams;
  const bool full = params_.scan_fov_deg >= 360.0;
  scan.angle_min = static_cast<float>(-0.5 * fov);
  scan.angle_increment = static_cast<float>(fov / (full ? n : std::max(1, n - 1)));
  scan.angle_max = static_cast<float>(scan.angle_min + scan.angle_increment * (n - 1));
  scan.scan_time = static_cast<float>(1.0 / params_.scan_rate_hz);
  scan.range_min = static_cast<float>(params_.scan_range_min);
  scan.range_max = static_cast<float>(params_.scan_range_max);
  scan.ranges.resize(n);
  const double t = now - simStart_;
  for (int k = 0; k < n; ++k) {
    const double a = truth.theta + scan.angle_min + k * static_cast<double>(scan.angle_increment);
    const double r = world_.rayCast({truth.x, truth.y}, a, params_.scan_range_max, t);
    // A beam that returns nothing reads +inf, as REP 117 asks.
    scan.ranges[k] =
        r >= params_.scan_range_max ? std::numeric_limits<float>::infinity() : static_cast<float>(r);
  }
  if (auto st = scanPub_->publish(scan); !st) spdlog::warn("scan not sent: {}", st.error());
}

void SimNode::publishStatus(double now) {
  const core::State& truth = base_.truth();
  msgs::dtrrt_msgs::SimStatus s;
  s.header.stamp = toStamp(now);
  s.header.frame_id = params_.frame_id;
  s.collisions = static_cast<std::uint32_t>(collisions_);
  s.in_collision = inCollision_;
  s.min_clearance = minClearance_;
  s.distance_travelled = distance_;
  s.x = truth.x;
  s.y = truth.y;
  s.theta = truth.theta;
  s.v = truth.v;
  s.omega = truth.omega;
  s.odom_error_m = base_.odometryError();
  s.commands = base_.commands();
  s.commands_refused = base_.refused();
  s.command_timeouts = base_.timeouts();
  s.timed_out = base_.timedOut();
  s.refusals = refusals_.counts();
  if (auto st = statusPub_->publish(s); !st) spdlog::warn("status not sent: {}", st.error());
}

std::string SimNode::summaryJson() const {
  std::lock_guard<std::mutex> lock(inboxMutex_);  // DDS callbacks may still run
  return fmt::format(
      R"({{"collisions": {}, "min_clearance_m": {:.4f}, "distance_m": {:.3f}, "x": {:.3f}, "y": {:.3f}, )"
      R"("odom_error_m": {:.4f}, "commands": {}, "commands_refused": {}, "command_timeouts": {}, )"
      R"("ticks": {}, "loop_rate_hz": {:.2f}, "jitter_p50_us": {:.1f}, "jitter_p99_us": {:.1f}, )"
      R"("jitter_max_us": {:.1f}}})",
      collisions_, minClearance_, distance_, base_.truth().x, base_.truth().y, base_.odometryError(),
      base_.commands(), base_.refused(), base_.timeouts(), jitterUs_.size(),
      loopSeconds_ > 0.0 ? static_cast<double>(jitterUs_.size()) / loopSeconds_ : 0.0,
      quantile(jitterUs_, 50), quantile(jitterUs_, 99),
      jitterUs_.empty() ? 0.0 : *std::max_element(jitterUs_.begin(), jitterUs_.end()));
}

int SimNode::run() {
  using Clock = std::chrono::steady_clock;
  const double dt = 1.0 / params_.rate_hz;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 * dt));
  const int odomEvery = std::max(1, static_cast<int>(std::lround(params_.rate_hz / params_.odom_rate_hz)));
  const int scanEvery = std::max(1, static_cast<int>(std::lround(params_.rate_hz / params_.scan_rate_hz)));
  const int statusEvery =
      std::max(1, static_cast<int>(std::lround(params_.rate_hz / params_.status_rate_hz)));
  const int bodyEvery = std::max(1, static_cast<int>(std::lround(params_.rate_hz / params_.fleet_rate_hz)));
  simStart_ = clock();
  const core::State& truth = base_.truth();
  const double clearance = world_.clearance({truth.x, truth.y}, 0.0) - limits_.radius;
  if (clearance < 0.0) spdlog::warn("the robot starts in collision (clearance {:.3f} m)", clearance);
  spdlog::info(
      "sim ready: robot at ({:.2f}, {:.2f}, {:.2f}), {} Hz, {} obstacles in the world; the base reads {} "
      "on {} ({})",
      truth.x, truth.y, truth.theta, params_.rate_hz, world_.shapes().size(),
      params_.cmd_vel_stamped ? "geometry_msgs/TwistStamped" : "geometry_msgs/Twist", params_.cmd_vel_topic,
      params_.ideal_base ? "an ideal base" : "delay, lag and drifting wheel odometry");
  jitterUs_.reserve(1 << 16);
  msgs::tf2_msgs::TFMessage fixed;
  fixed.transforms.push_back(toTransform({}, simStart_, params_.child_frame_id, params_.laser_frame_id));
  if (auto st = tfStaticPub_->publish(fixed); !st) spdlog::warn("tf_static not sent: {}", st.error());
  auto next = Clock::now();
  const auto loopStart = Clock::now();
  for (long tick = 0; !runtime::stopRequested(); ++tick) {
    next += period;
    if (!runtime::sleepUntil(next)) break;
    const double lateUs = 1e-3 * static_cast<double>((Clock::now() - next).count());
    if (jitterUs_.size() < (1u << 20)) jitterUs_.push_back(std::max(0.0, lateUs));
    const double now = clock();
    step(now, dt);
    if (tick % odomEvery == 0) {
      // The base's wheel odometry in its own frame (it drifts), and the truth in the world's, for judging.
      const core::State& odom = base_.odometry();
      (void)odomPub_->publish(toOdometry(odom, now, params_.odom_frame_id, params_.child_frame_id));
      (void)truthPub_->publish(toOdometry(base_.truth(), now, params_.frame_id, params_.child_frame_id));
      msgs::tf2_msgs::TFMessage tf;
      tf.transforms.push_back(toTransform(odom, now, params_.odom_frame_id, params_.child_frame_id));
      (void)tfPub_->publish(tf);
    }
    if (tick % scanEvery == 0) publishScan(now);
    if (tick % statusEvery == 0) publishStatus(now);
    if (bodyPub_ && tick % bodyEvery == 0) publishBody(now);
    if (Clock::now() - next > 20 * period) next = Clock::now();  // fell far behind (suspended): do not race
  }
  loopSeconds_ = std::chrono::duration<double>(Clock::now() - loopStart).count();
  const std::string summary = summaryJson();
  spdlog::info("sim summary {}", summary);
  if (auto written = writeSummaryFile(params_.summary_file, summary); !written) {
    spdlog::error("summary: {}", written.error());
  }
  return 0;
}

}  // namespace dtrrt::sim
