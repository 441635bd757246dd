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

constexpr const char* kDeadlineMissed = "trajectory deadline missed";
constexpr std::size_t kMaxOtherRobots = 64;  // a bound on what a flood of made-up names can cost
constexpr double kBodyFreshS = 1.0;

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

SimNode::SimNode(SimParams params, core::RobotLimits limits, World world)
    : params_(std::move(params)),
      limits_(limits),
      world_(std::move(world)),
      controller_(OnboardParams{limits,
                                {.kx = params_.kx, .ky = params_.ky, .ktheta = params_.ktheta},
                                params_.stale_period_s,
                                params_.max_position_jump,
                                params_.max_clock_skew_s}),
      // React within a scan's age plus a control cycle.
      monitor_(CollisionMonitorParams{limits, params_.monitor_margin_m,
                                      1.0 / params_.scan_rate_hz + 1.0 / params_.rate_hz}),
      binding_(params_.stale_period_s) {
  state_ = {params_.start_x, params_.start_y, params_.start_theta, 0.0, 0.0};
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

  transport::QosSettings qos = transport::qos(transport::QosProfile::kTrajectory);
  qos.deadline = std::chrono::nanoseconds(static_cast<std::int64_t>(params_.stale_period_s * 1e9));
  qos.liveliness_lease =
      std::chrono::nanoseconds(static_cast<std::int64_t>(params_.liveliness_lease_s * 1e9));
  transport::ReaderEvents events;
  events.on_liveliness_changed = [this](const transport::LivelinessChangedStatus& s) {
    if (s.alive_count_change >= 0) return;
    std::lock_guard<std::mutex> lock(inboxMutex_);
    // The followed planner's loss counts even while another writer is alive: a restarted planner may be
    // matched before the dead one's lease ran out, and the robot does not follow that one yet.
    const bool followed = binding_.isBound(s.last_writer);
    spdlog::info("trajectory writer {} lost its liveliness ({} alive{})", s.last_writer.str(), s.alive_count,
                 followed ? ", the followed planner" : "");
    if (followed || s.alive_count == 0) plannerLostReason_ = "planner liveliness lost";
  };
  events.on_deadline_missed = [this](const transport::DeadlineMissedStatus&) {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    plannerLostReason_ = kDeadlineMissed;
  };
  auto sub = participant_->createSubscriber<msgs::dtrrt_msgs::Trajectory>(
      "trajectory", qos,
      [this](const msgs::dtrrt_msgs::Trajectory& msg, const transport::SampleInfo& info) {
        std::lock_guard<std::mutex> lock(inboxMutex_);
        if (!binding_.admit(info.writer, clock())) {
          ignoredWriterNotice_ =
              "ignoring trajectory " + std::to_string(msg.id) + ": the robot follows another planner";
          ignoredWriter_ = info.writer.str();
          return;
        }
        inbox_ = fromMsg(msg);
        // Send to arrival; on two computers this includes their clock offset.
        if (latencyMs_.size() < (1u << 20)) latencyMs_.push_back(1e3 * (clock() - inbox_->start));
      },
      events);
  if (!sub) return Error{"cannot subscribe to trajectory: " + sub.error()};
  trajSub_ = std::move(sub.value());
  return params_.fleet_topic.empty() ? Expected<void>{} : connectFleet();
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
  msgs::dtrrt_msgs::FleetBody b;
  b.header.stamp = toStamp(now);
  b.header.frame_id = params_.frame_id;
  b.robot = robotId_;
  b.x = state_.x;
  b.y = state_.y;
  b.theta = state_.theta;
  b.v = state_.v;
  b.omega = state_.omega;
  b.radius = limits_.radius;
  if (auto st = bodyPub_->publish(b); !st) spdlog::warn("fleet body not sent: {}", st.error());
}

// The other robots stay where they were last heard of: a robot whose simulator stopped is still standing
// there.
void SimNode::takeOtherRobots() {
  std::vector<Shape> others;
  {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    // Also when nothing new arrived, once a second: a body that went quiet must lose its velocity.
    if (!otherBodiesChanged_ && clock() - lastBodiesTaken_ < kBodyFreshS) return;
    lastBodiesTaken_ = clock();
    otherBodiesChanged_ = false;
    movers_.clear();
    for (const auto& [name, heard] : otherBodies_) {
      const auto& b = heard.body;
      // A body not heard of for a second is where it was last, at rest: a simulator that stopped leaves its
      // robot standing, and an old velocity must not be extrapolated for ever.
      const bool fresh = clock() - heard.arrival < kBodyFreshS;
      movers_.push_back({{b.x, b.y, b.theta, fresh ? b.v : 0.0, fresh ? b.omega : 0.0}, b.radius});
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

void SimNode::takeInbox(double now) {
  std::optional<TimedTrajectory> received;
  std::string lost;
  std::string ignored;
  std::string ignoredWriter;
  {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    received.swap(inbox_);
    lost.swap(plannerLostReason_);
    ignored.swap(ignoredWriterNotice_);
    ignoredWriter.swap(ignoredWriter_);
  }
  if (!ignored.empty()) refusals_.note("trajectory", ignored, "ignored", "writer " + ignoredWriter);
  if (!lost.empty() && !received) {
    // At rest and following no trajectory (the last one ended), the robot hears nothing from a planner with
    // nothing to do: a missed deadline then is no news (a lost liveliness still is).
    const bool atRestFollowingNothing =
        controller_.mode() == ControlMode::Stopped && controller_.trajectoryId() == 0;
    if (atRestFollowingNothing && lost == kDeadlineMissed) {
      spdlog::debug("{} while at rest, following no trajectory", lost);
    } else {
      spdlog::warn("{}: braking to a stop", lost);
    }
    controller_.plannerLost(lost);
  }
  if (received) {
    const std::uint64_t id = received->id;
    if (auto err = controller_.accept(std::move(*received), state_, now); !err) {
      ++refusedTrajectories_;
      refusals_.note("trajectory", "trajectory " + std::to_string(id) + ": " + err.error());
    }
  }
}

void SimNode::monitorStopZone(double now) {
  if (!params_.collision_monitor) return;
  const std::vector<core::State> path = controller_.intendedPath(now, monitor_.horizon(), 0.02);
  Intrusion in = monitor_.check(state_, scanPoints_, path);
  const bool byLaser = in.intruded;
  // Another robot is checked against where this one would go if it were not stopped, so that a stop for a
  // robot on a collision course ends only when the course no longer collides, not once this one is at rest.
  if (!byLaser)
    in = monitor_.checkMovers(state_, movers_, controller_.pathIfReleased(now, monitor_.horizon(), 0.02));
  if (in.intruded) {
    const std::string what = byLaser ? fmt::format("obstacle {:.2f} m away in the stop zone", in.distance)
                                     : fmt::format("robot {:.2f} m away on a collision course", in.distance);
    if (!controller_.protectiveStopActive()) {
      ++protectiveStops_;
      spdlog::warn("collision monitor: {} ({:.2f} m at v {:.2f}): braking", what, in.zoneLength, state_.v);
    }
    lastIntrusion_ = now;
    controller_.protectiveStop("collision monitor: " + what);
  } else if (controller_.protectiveStopActive() && now - lastIntrusion_ > 0.5) {
    // Held a little after the zone clears, so that a flickering beam does not start and stop the robot.
    spdlog::info("collision monitor: stop zone clear");
    controller_.clearProtectiveStop();
  }
}

void SimNode::dropObstacleAhead() {
  Shape s;
  s.kind = Shape::Kind::Circle;
  s.radius = params_.drop_obstacle_radius;
  const double d = params_.drop_obstacle_distance + s.radius;
  s.path = {{state_.x + d * std::cos(state_.theta), state_.y + d * std::sin(state_.theta)}};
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
  takeInbox(now);
  takeOtherRobots();
  monitorStopZone(now);
  const core::Velocity cmd = controller_.update(state_, now, dt);
  const core::State before = state_;
  state_ = core::integrate(state_, cmd, dt);
  distance_ += std::hypot(state_.x - before.x, state_.y - before.y);
  const double clearance = world_.clearance({state_.x, state_.y}, now - simStart_) - limits_.radius;
  minClearance_ = std::min(minClearance_, clearance);
  const bool colliding = clearance < 0.0;
  if (colliding && !inCollision_) {
    ++collisions_;
    spdlog::error("COLLISION #{} at ({:.2f}, {:.2f}), penetration {:.3f} m", collisions_, state_.x, state_.y,
                  -clearance);
  }
  inCollision_ = colliding;
  if (controller_.mode() != lastMode_) {
    lastMode_ = controller_.mode();
    spdlog::info("mode: {} ({}) at ({:.2f}, {:.2f}), v {:.2f}", toString(lastMode_), controller_.reason(),
                 state_.x, state_.y, state_.v);
  }
}

void SimNode::publishScan(double now) {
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
    const double a = state_.theta + scan.angle_min + k * static_cast<double>(scan.angle_increment);
    const double r = world_.rayCast({state_.x, state_.y}, a, params_.scan_range_max, t);
    // A beam that returns nothing reads +inf, as REP 117 asks.
    scan.ranges[k] =
        r >= params_.scan_range_max ? std::numeric_limits<float>::infinity() : static_cast<float>(r);
  }
  scanPoints_ =
      scanPoints(state_, scan.angle_min, scan.angle_increment, scan.ranges, scan.range_min, scan.range_max);
  if (auto st = scanPub_->publish(scan); !st) spdlog::warn("scan not sent: {}", st.error());
}

void SimNode::publishStatus(double now) {
  msgs::dtrrt_msgs::SimStatus s;
  s.header.stamp = toStamp(now);
  s.header.frame_id = params_.frame_id;
  s.mode = static_cast<std::uint8_t>(controller_.mode());
  s.reason = controller_.reason();
  s.trajectory_id = controller_.trajectoryId();
  s.collisions = static_cast<std::uint32_t>(collisions_);
  s.in_collision = inCollision_;
  s.min_clearance = minClearance_;
  s.distance_travelled = distance_;
  s.x = state_.x;
  s.y = state_.y;
  s.theta = state_.theta;
  s.v = state_.v;
  s.omega = state_.omega;
  {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    s.trajectory_writers = binding_.writersHeard(now);
    s.ignored_trajectories = binding_.ignored();
  }
  s.refused_trajectories = refusedTrajectories_;
  s.last_refusal = refusals_.last().substr(0, 255);
  s.refusals = refusals_.counts();
  s.clock_offset_s = controller_.clockOffset().value_or(0.0);
  s.clock_skewed = controller_.clockSkewed();
  s.protective_stop = controller_.protectiveStopActive();
  s.protective_stops = protectiveStops_;
  if (auto st = statusPub_->publish(s); !st) spdlog::warn("status not sent: {}", st.error());
}

std::string SimNode::summaryJson() const {
  std::lock_guard<std::mutex> lock(inboxMutex_);  // DDS callbacks may still run
  return fmt::format(
      R"({{"collisions": {}, "min_clearance_m": {:.4f}, "distance_m": {:.3f}, "x": {:.3f}, "y": {:.3f}, )"
      R"("ignored_trajectories": {}, "refused_trajectories": {}, "protective_stops": {}, )"
      R"("clock_skewed": {}, "clock_offset_s": {:.3f}, "trajectory_latency_p50_ms": {:.2f}, )"
      R"("trajectory_latency_p99_ms": {:.2f}, )"
      R"("ticks": {}, "loop_rate_hz": {:.2f}, "jitter_p50_us": {:.1f}, "jitter_p99_us": {:.1f}, )"
      R"("jitter_max_us": {:.1f}}})",
      collisions_, minClearance_, distance_, state_.x, state_.y, binding_.ignored(), refusedTrajectories_,
      protectiveStops_, controller_.clockSkewed(), controller_.clockOffset().value_or(0.0),
      quantile(latencyMs_, 50), quantile(latencyMs_, 99), jitterUs_.size(),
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
  const double clearance = world_.clearance({state_.x, state_.y}, 0.0) - limits_.radius;
  if (clearance < 0.0) spdlog::warn("the robot starts in collision (clearance {:.3f} m)", clearance);
  spdlog::info("sim ready: robot at ({:.2f}, {:.2f}, {:.2f}), {} Hz, {} obstacles in the world", state_.x,
               state_.y, state_.theta, params_.rate_hz, world_.shapes().size());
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
      // The simulated odometry does not drift: odom and the world frame coincide, ground truth is in the
      // latter.
      (void)odomPub_->publish(toOdometry(state_, now, params_.odom_frame_id, params_.child_frame_id));
      (void)truthPub_->publish(toOdometry(state_, now, params_.frame_id, params_.child_frame_id));
      msgs::tf2_msgs::TFMessage tf;
      tf.transforms.push_back(toTransform(state_, now, params_.odom_frame_id, params_.child_frame_id));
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
  if (!params_.summary_file.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(params_.summary_file).parent_path(), ec);
    // Whole or not at all: scripts and tests parse this file as soon as they see it.
    if (auto written = writeFileAtomically(params_.summary_file, summary + "\n"); !written)
      spdlog::error("summary: {}", written.error());
  }
  return 0;
}

}  // namespace dtrrt::sim
