#include "controller_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "controller_adapter.hpp"
#include "dtrrt/atomic_file.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/eval/statistics.hpp"
#include "dtrrt/runtime/frame_msgs.hpp"

namespace dtrrt::controller {
namespace {

constexpr const char* kDeadlineMissed = "trajectory deadline missed";
constexpr std::size_t kMaxOtherRobots = 64;  // a bound on what a flood of made-up names can cost
constexpr double kBodyFreshS = 1.0;
constexpr std::size_t kMaxSamples =
    1u << 20;  // figures kept (6 h at 50 Hz): a node that runs for weeks stays flat

double steadySeconds() {
  return 1e-9 * static_cast<double>(runtime::steadyNowNs());
}

double quantile(const std::vector<double>& v, double p) {
  return v.empty() ? -1.0 : eval::percentile(v, p);
}

void keep(std::vector<double>& v, double x) {
  if (v.size() < kMaxSamples) v.push_back(x);
}

ControllerParams controllerParams(const ControllerNodeParams& p, const core::RobotLimits& limits) {
  ControllerParams c;
  c.onboard = OnboardParams{limits,
                            {.kx = p.kx, .ky = p.ky, .ktheta = p.ktheta},
                            p.stale_period_s,
                            p.max_position_jump,
                            p.max_clock_skew_s};
  c.trackingFrame = p.tracking_frame;
  c.odomFrame = p.odom_frame;
  c.odomTimeout = p.odom_timeout_s;
  c.collisionMonitor = p.collision_monitor;
  c.monitorMargin = p.monitor_margin_m;
  c.scanTimeout = p.scan_timeout_s;
  c.maxFrameJump = p.max_frame_jump_m;
  c.baseMismatchV = p.base_mismatch_v;
  c.baseMismatchOmega = p.base_mismatch_omega;
  c.baseMismatchFor = p.base_mismatch_s;
  return c;
}

}  // namespace

Expected<std::unique_ptr<ControllerNode>> ControllerNode::create(
    const ControllerNodeParams& params, const transport::TransportOptions& transport) {
  using R = Expected<std::unique_ptr<ControllerNode>>;
  auto limits = core::loadRobotLimits(params.robot_file);
  if (!limits) return R::failure(limits.error());
  std::unique_ptr<ControllerNode> node(new ControllerNode(params, *limits));
  if (auto err = node->connect(transport); !err) return R::failure(err.error());
  return node;
}

ControllerNode::ControllerNode(ControllerNodeParams params, core::RobotLimits limits)
    : params_(std::move(params)),
      limits_(limits),
      controller_(controllerParams(params_, limits_)),
      binding_(params_.stale_period_s) {
  runtime::MotionGate::Limits gate;
  gate.max_speed = 1.5 * limits_.maxV;
  gate.max_turn_rate = 1.5 * limits_.maxOmega;
  odomGate_ = runtime::MotionGate(gate);
}

Expected<void> ControllerNode::connect(const transport::TransportOptions& transport) {
  auto participant = transport::Participant::create(transport);
  if (!participant) return Error{"DDS participant: " + participant.error()};
  participant_ = std::move(participant.value());
  // cmd_vel as Nav2 sends it: reliable, volatile, depth 1, which matches best-effort and reliable readers.
  transport::QosSettings cmdQos;
  cmdQos.depth = 1;
  if (params_.cmd_vel_stamped) {
    auto pub =
        participant_->createPublisher<msgs::geometry_msgs::TwistStamped>(params_.cmd_vel_topic, cmdQos);
    if (!pub) return Error{"cmd_vel: " + pub.error()};
    twistStampedPub_ = std::move(pub.value());
  } else {
    auto pub = participant_->createPublisher<msgs::geometry_msgs::Twist>(params_.cmd_vel_topic, cmdQos);
    if (!pub) return Error{"cmd_vel: " + pub.error()};
    twistPub_ = std::move(pub.value());
  }
  auto status = participant_->createPublisher<msgs::dtrrt_msgs::ControllerStatus>(
      "controller_status", transport::QosProfile::kSensor);
  if (!status) return Error{"controller_status: " + status.error()};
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
    if (followed || s.alive_count == 0) inbox_.plannerLost = "planner liveliness lost";
  };
  events.on_deadline_missed = [this](const transport::DeadlineMissedStatus&) {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    inbox_.plannerLost = kDeadlineMissed;
  };
  auto sub = participant_->createSubscriber<msgs::dtrrt_msgs::Trajectory>(
      "trajectory", qos,
      [this](const msgs::dtrrt_msgs::Trajectory& msg, const transport::SampleInfo& info) {
        std::lock_guard<std::mutex> lock(inboxMutex_);
        if (!binding_.admit(info.writer, clock())) {
          inbox_.ignored.push_back("ignoring trajectory " + std::to_string(msg.id) +
                                   ": the robot follows another planner (writer " + info.writer.str() + ")");
          return;
        }
        if (inbox_.trajectories.size() < 8)
          inbox_.trajectories.emplace_back(fromMsg(msg), msg.header.frame_id);
      },
      events);
  if (!sub) return Error{"cannot subscribe to trajectory: " + sub.error()};
  trajSub_ = std::move(sub.value());
  if (auto err = connectInputs(); !err) return err;
  return params_.fleet_topic.empty() ? Expected<void>{} : connectFleet();
}

Expected<void> ControllerNode::connectInputs() {
  using transport::QosProfile;
  // Best effort and volatile readers match every base's writers, sensor-data QoS included (ROS2-INTERFACES).
  auto odom = participant_->createSubscriber<msgs::nav_msgs::Odometry>(
      params_.odom_topic, QosProfile::kSensor, [this](const msgs::nav_msgs::Odometry& msg) {
        auto r = runtime::odometryFromMsg(msg);
        std::lock_guard<std::mutex> lock(inboxMutex_);
        if (!r) {
          inbox_.refusals.push_back("odom: " + r.error());
        } else if (r->frame != params_.odom_frame) {
          inbox_.refusals.push_back("odom: in frame '" + r->frame + "', expected '" + params_.odom_frame +
                                    "' (odom_frame)");
        } else {
          const auto gate = odomGate_.check(r->state.x, r->state.y, r->state.theta, r->stamp);
          if (!gate.reason.empty()) inbox_.refusals.push_back("odom: " + gate.reason);
          if (!gate.accepted()) return;
          inbox_.odom = OdomSample{r->stamp, r->state};
          if (inbox_.odomArrival < 0.0) inbox_.odomArrival = steadySeconds();
        }
      });
  if (!odom) return Error{"odom: " + odom.error()};
  odomSub_ = std::move(odom.value());
  auto tf = participant_->createSubscriber<msgs::tf2_msgs::TFMessage>(
      "tf", QosProfile::kSensor, [this](const msgs::tf2_msgs::TFMessage& msg) {
        auto t = runtime::findTransform(msg, params_.tracking_frame, params_.odom_frame);
        if (!t) return;
        std::lock_guard<std::mutex> lock(inboxMutex_);
        if (!*t) {
          inbox_.refusals.push_back("tf: " + t->error());
          return;
        }
        inbox_.mapToOdom = (*t)->pose;
        inbox_.mapToOdomStamp = (*t)->stamp;
      });
  if (!tf) return Error{"tf: " + tf.error()};
  tfSub_ = std::move(tf.value());
  auto tfStatic = participant_->createSubscriber<msgs::tf2_msgs::TFMessage>(
      "tf_static", transport::readerQos(QosProfile::kMap), [this](const msgs::tf2_msgs::TFMessage& msg) {
        std::lock_guard<std::mutex> lock(inboxMutex_);
        for (const auto& t : msg.transforms) {
          auto pose = runtime::planarTransform(t.transform);
          if (pose && staticFrames_.size() < 256)
            staticFrames_[t.child_frame_id] = {t.header.frame_id, *pose};
        }
      });
  if (!tfStatic) return Error{"tf_static: " + tfStatic.error()};
  tfStaticSub_ = std::move(tfStatic.value());
  if (!params_.collision_monitor) return {};
  auto scan = participant_->createSubscriber<msgs::sensor_msgs::LaserScan>(
      params_.scan_topic, QosProfile::kSensor, [this](const msgs::sensor_msgs::LaserScan& msg) {
        std::lock_guard<std::mutex> lock(inboxMutex_);
        // The laser's mounting on the base (tf_static); at the base's centre until it is heard.
        auto s = scanFromMsg(msg, mountOf(msg.header.frame_id).value_or(core::Pose2{}));
        if (!s) {
          inbox_.refusals.push_back("scan: " + s.error());
          return;
        }
        inbox_.scan = std::move(*s);
      });
  if (!scan) return Error{"scan: " + scan.error()};
  scanSub_ = std::move(scan.value());
  return {};
}

std::optional<core::Pose2> ControllerNode::mountOf(const std::string& frame) const {
  core::Pose2 pose;
  std::string at = frame;
  for (int hops = 0; hops < 16; ++hops) {
    if (at == params_.base_frame) return pose;
    const auto it = staticFrames_.find(at);
    if (it == staticFrames_.end()) return std::nullopt;
    pose = core::compose(it->second.second, pose);
    at = it->second.first;
  }
  return std::nullopt;
}

Expected<void> ControllerNode::connectFleet() {
  robotId_ = participant_->options().ns.empty() ? participant_->guid() : participant_->options().ns;
  auto sub = participant_->createSubscriber<msgs::dtrrt_msgs::FleetBody>(
      params_.fleet_topic, transport::QosProfile::kSensor, [this](const msgs::dtrrt_msgs::FleetBody& b) {
        if (b.robot == robotId_) return;
        const bool finite = std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.theta) &&
                            std::isfinite(b.v) && std::isfinite(b.omega) && std::isfinite(b.radius);
        // A NaN velocity would make every prediction NaN, and the monitor would never see that robot coming.
        std::lock_guard<std::mutex> lock(inboxMutex_);
        if (!finite || b.radius <= 0.0 || b.radius > 10.0 || std::abs(b.v) > 10.0 ||
            std::abs(b.omega) > 10.0) {
          inbox_.refusals.push_back("fleet: body of " + b.robot.substr(0, 64) +
                                    " is not finite or has a radius or velocity out of range");
          return;
        }
        auto it = otherBodies_.find(b.robot);
        if (it == otherBodies_.end() && otherBodies_.size() >= kMaxOtherRobots) {
          inbox_.refusals.push_back("fleet: more than " + std::to_string(kMaxOtherRobots) +
                                    " other robots; " + b.robot.substr(0, 64) + " is ignored");
          return;
        }
        otherBodies_[b.robot] = {b, clock()};
      });
  if (!sub) return Error{"fleet: " + sub.error()};
  bodySub_ = std::move(sub.value());
  spdlog::info("fleet: watching the other robots on {}", bodySub_->topic());
  return {};
}

void ControllerNode::drainInbox(double now) {
  Inbox in;
  std::vector<Mover> movers;
  {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    std::swap(in, inbox_);
    for (const auto& [name, heard] : otherBodies_) {
      const auto& b = heard.body;
      // A body not heard of for a second is where it was last, at rest.
      const bool fresh = now - heard.arrival < kBodyFreshS;
      movers.push_back({{b.x, b.y, b.theta, fresh ? b.v : 0.0, fresh ? b.omega : 0.0}, b.radius});
    }
  }
  controller_.setMovers(std::move(movers));
  for (const auto& r : in.refusals) {
    const auto colon = r.find(": ");
    refusals_.note(r.substr(0, colon), r.substr(colon + 2));
  }
  for (const auto& i : in.ignored)
    refusals_.note("trajectory", i.substr(0, i.find(" (writer")), "ignored",
                   i.substr(i.find(" (writer") + 2));
  if (in.odom) controller_.onOdometry(*in.odom);
  if (in.odomArrival >= 0.0 && pendingOdomArrival_ < 0.0) pendingOdomArrival_ = in.odomArrival;
  if (in.mapToOdom) controller_.onMapToOdom(*in.mapToOdom, in.mapToOdomStamp);
  if (in.scan) controller_.onScan(std::move(*in.scan));
  if (!in.plannerLost.empty() && in.trajectories.empty()) {
    // At rest and following no trajectory (the last one ended), the robot hears nothing from a planner with
    // nothing to do: a missed deadline then is no news (a lost liveliness still is).
    const bool idle = controller_.mode() == ControlMode::Stopped && controller_.trajectoryId() == 0;
    if (idle && in.plannerLost == kDeadlineMissed) {
      spdlog::debug("{} while at rest, following no trajectory", in.plannerLost);
    } else {
      spdlog::warn("{}: braking to a stop", in.plannerLost);
    }
    controller_.onPlannerLost(in.plannerLost);
  }
  for (auto& [traj, frame] : in.trajectories) {
    const std::uint64_t id = traj.id;
    if (auto err = controller_.onTrajectory(std::move(traj), frame, now); !err) {
      ++refusedTrajectories_;
      refusals_.note("trajectory", "trajectory " + std::to_string(id) + ": " + err.error());
    }
  }
}

void ControllerNode::sendCommand(const core::Velocity& cmd, double now) {
  Expected<void> sent;
  if (twistStampedPub_) {
    sent = twistStampedPub_->publish(
        toTwistStamped(cmd, params_.cmd_vel_zero_stamp ? 0.0 : now, params_.base_frame));
  } else {
    sent = twistPub_->publish(toTwist(cmd));
  }
  if (!sent) {
    badInput_.warn("cmd_vel", "cmd_vel not sent: " + sent.error());
    return;
  }
  ++commandsSent_;
  const double t = steadySeconds();
  if (lastSend_ >= 0.0) keep(periodMs_, 1e3 * (t - lastSend_));
  lastSend_ = t;
  if (pendingOdomArrival_ >= 0.0) keep(odomToCmdMs_, 1e3 * (t - pendingOdomArrival_));
  pendingOdomArrival_ = -1.0;
}

void ControllerNode::publishStatus(double now) {
  msgs::dtrrt_msgs::ControllerStatus s;
  s.header.stamp = runtime::toStamp(now);
  s.header.frame_id = params_.tracking_frame;
  s.mode = toMsgMode(controller_.mode());
  s.reason = controller_.reason().substr(0, 255);
  s.trajectory_id = controller_.trajectoryId();
  if (const auto r = controller_.robot()) {
    s.x = r->x;
    s.y = r->y;
    s.theta = r->theta;
    s.v = r->v;
    s.omega = r->omega;
  }
  s.cmd_v = controller_.lastCommand().v;
  s.cmd_omega = controller_.lastCommand().omega;
  s.cross_track_error = controller_.trackingError().crossTrack;
  s.along_track_error = controller_.trackingError().alongTrack;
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
  s.protective_stops = controller_.protectiveStops();
  s.base_fault = controller_.baseFault();
  s.odom_age_s = controller_.odomAge(now);
  s.scan_age_s = controller_.scanAge(now);
  if (auto st = statusPub_->publish(s); !st) badInput_.warn("status", "status not sent: " + st.error());
}

void ControllerNode::logNotices() {
  if (!controller_.notice().empty()) {
    spdlog::warn("{}", controller_.notice());
    controller_.clearNotice();
  }
  if (controller_.mode() != lastMode_ ||
      (controller_.mode() != ControlMode::Tracking && controller_.reason() != lastReason_)) {
    lastMode_ = controller_.mode();
    lastReason_ = controller_.reason();
    const auto r = controller_.robot();
    spdlog::info("mode: {} ({}) at ({:.2f}, {:.2f}), v {:.2f}", toString(lastMode_), lastReason_,
                 r ? r->x : 0.0, r ? r->y : 0.0, r ? r->v : 0.0);
  }
}

std::string ControllerNode::summaryJson() const {
  return fmt::format(
      R"({{"commands": {}, "cmd_period_p50_ms": {:.2f}, "cmd_period_p99_ms": {:.2f}, )"
      R"("odom_to_cmd_p50_ms": {:.2f}, "odom_to_cmd_p99_ms": {:.2f}, "cross_track_p50_m": {:.4f}, )"
      R"("cross_track_p95_m": {:.4f}, "along_track_p50_m": {:.4f}, "along_track_p95_m": {:.4f}, )"
      R"("refused_trajectories": {}, "ignored_trajectories": {}, "protective_stops": {}, "base_fault": {}, )"
      R"("clock_skewed": {}, "clock_offset_s": {:.3f}}})",
      commandsSent_, quantile(periodMs_, 50), quantile(periodMs_, 99), quantile(odomToCmdMs_, 50),
      quantile(odomToCmdMs_, 99), quantile(crossTrack_, 50), quantile(crossTrack_, 95),
      quantile(alongTrack_, 50), quantile(alongTrack_, 95), refusedTrajectories_, binding_.ignored(),
      controller_.protectiveStops(), controller_.baseFault(), controller_.clockSkewed(),
      controller_.clockOffset().value_or(0.0));
}

int ControllerNode::run() {
  using Clock = std::chrono::steady_clock;
  const double dt = 1.0 / params_.rate_hz;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 * dt));
  const int statusEvery =
      std::max(1, static_cast<int>(std::lround(params_.rate_hz / params_.status_rate_hz)));
  spdlog::info(
      "controller ready: {} Hz, cmd_vel on {} as {}, tracking in {}", params_.rate_hz, params_.cmd_vel_topic,
      params_.cmd_vel_stamped ? "geometry_msgs/TwistStamped" : "geometry_msgs/Twist", params_.tracking_frame);
  auto next = Clock::now();
  for (long tick = 0; !runtime::stopRequested(); ++tick) {
    next += period;
    if (!runtime::sleepUntil(next)) break;
    const double now = clock();
    drainInbox(now);
    const core::Velocity cmd = controller_.step(now, dt);
    sendCommand(cmd, now);
    if (controller_.mode() == ControlMode::Tracking) {
      keep(crossTrack_, std::abs(controller_.trackingError().crossTrack));
      keep(alongTrack_, std::abs(controller_.trackingError().alongTrack));
    }
    logNotices();
    if (tick % statusEvery == 0) publishStatus(now);
    if (Clock::now() - next > 20 * period) next = Clock::now();  // fell far behind (suspended): do not race
  }
  // The last word to the base is a stop, not silence: its own timeout would brake it anyway, later.
  sendCommand({0.0, 0.0}, clock());
  const std::string summary = summaryJson();
  spdlog::info("controller summary {}", summary);
  if (auto written = writeSummaryFile(params_.summary_file, summary); !written) {
    spdlog::error("summary: {}", written.error());
  }
  return 0;
}

}  // namespace dtrrt::controller
