#include "planner_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#include "dtrrt/core/params.hpp"
#include "dtrrt/eval/cpu_clock.hpp"
#include "dtrrt/eval/statistics.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "planner_adapter.hpp"

namespace dtrrt::planner {
namespace {

// A pose estimate places the robot only while no map -> odom has come on tf for this long.
constexpr double kTfSilentS = 1.0;

// A summary figure that stays a JSON number for an empty sample.
double quantile(const std::vector<double>& v, double p) {
  return v.empty() ? -1.0 : eval::percentile(v, p);
}

using runtime::wallSeconds;

double steadySeconds() {
  return 1e-9 * static_cast<double>(runtime::steadyNowNs());
}

/// Moves a created endpoint into `out`, or returns why it could not be created.
template <typename T>
std::string created(Expected<std::unique_ptr<T>>&& r, std::unique_ptr<T>& out, const char* what) {
  if (!r) return std::string(what) + ": " + r.error() + "; ";
  out = std::move(r).value();
  return {};
}

}  // namespace

Expected<std::unique_ptr<PlannerNode>> PlannerNode::create(const PlannerNodeParams& params,
                                                           const transport::TransportOptions& transport) {
  using R = Expected<std::unique_ptr<PlannerNode>>;
  auto limits = core::loadRobotLimits(params.robot_file);
  if (!limits) return R::failure(limits.error());
  spdlog::info(
      "robot {}: radius {} m, v_max {} m/s, omega_max {} rad/s, a_max {} m/s^2, alpha_max {} rad/s^2",
      limits->name, limits->radius, limits->maxV, limits->maxOmega, limits->maxAccel, limits->maxAlpha);
  std::unique_ptr<PlannerNode> node(new PlannerNode(params, *limits, withAicardiFactor(params)));
  if (auto err = node->connect(transport); !err) return R::failure(err.error());
  return node;
}

PlannerNode::PlannerNode(PlannerNodeParams params, core::RobotLimits limits,
                         core::PlannerParams plannerParams)
    : params_(std::move(params)),
      exec_(limits, plannerParams, params_.exec, params_.seed),
      frames_(params_.frame_id == params_.odom_frame) {
  // The robot's own limits, with room for odometry noise and localization corrections.
  runtime::MotionGate::Limits gate;
  gate.max_speed = 1.5 * limits.maxV;
  gate.max_turn_rate = 1.5 * limits.maxOmega;
  odomGate_ = runtime::MotionGate(gate);
  poseGate_ = runtime::MotionGate(gate);
}

Expected<void> PlannerNode::connect(const transport::TransportOptions& transport) {
  auto participant = transport::Participant::create(transport);
  if (!participant) return Error{"DDS participant: " + participant.error()};
  participant_ = std::move(participant.value());
  auto& p = *participant_;
  using transport::QosProfile;

  transport::QosSettings trajQos = transport::qos(QosProfile::kTrajectory);
  trajQos.deadline = std::chrono::nanoseconds(static_cast<std::int64_t>(params_.deadline_s * 1e9));
  trajQos.liveliness_lease =
      std::chrono::nanoseconds(static_cast<std::int64_t>(params_.liveliness_lease_s * 1e9));
  std::string err;
  err +=
      created(p.createPublisher<msgs::dtrrt_msgs::Trajectory>("trajectory", trajQos), trajPub_, "trajectory");
  err += created(p.createPublisher<msgs::nav_msgs::Path>("plan", QosProfile::kTrajectory), pathPub_, "plan");
  err += created(p.createPublisher<msgs::dtrrt_msgs::PlannerTrees>("planner_trees", QosProfile::kMap),
                 treesPub_, "planner_trees");
  err += created(p.createPublisher<msgs::dtrrt_msgs::PlannerStatus>("planner_status", QosProfile::kCommand),
                 statusPub_, "planner_status");

  auto store = [this](auto member) {
    return [this, member](const auto& msg) {
      std::lock_guard<std::mutex> lock(inboxMutex_);
      inbox_.*member = msg;
    };
  };
  err += created(p.createSubscriber<msgs::nav_msgs::OccupancyGrid>(
                     "map", QosProfile::kMap,
                     std::function<void(const msgs::nav_msgs::OccupancyGrid&)>(store(&Inbox::map))),
                 mapSub_, "map");
  transport::QosSettings updatesQos = transport::readerQos(QosProfile::kMap);
  updatesQos.depth = 64;
  err += created(p.createSubscriber<msgs::map_msgs::OccupancyGridUpdate>(
                     "map_updates", updatesQos,
                     [this](const msgs::map_msgs::OccupancyGridUpdate& msg) {
                       {
                         std::lock_guard<std::mutex> lock(inboxMutex_);
                         inbox_.updates.push_back(msg);
                         if (inbox_.firstUpdateArrival < 0.0) inbox_.firstUpdateArrival = steadySeconds();
                         updatePending_ = true;
                       }
                       // The trees are repaired at once, not at the next cycle (see run()).
                       runtime::wakeSleepers();
                     }),
                 updateSub_, "map_updates");
  err += created(p.createSubscriber<msgs::geometry_msgs::PoseStamped>(
                     "goal_pose", QosProfile::kGoal,
                     [this](const msgs::geometry_msgs::PoseStamped& msg) {
                       std::lock_guard<std::mutex> lock(inboxMutex_);
                       if (inbox_.goals.size() < 64) inbox_.goals.push_back(msg);
                     }),
                 goalSub_, "goal_pose");
  err +=
      created(p.createSubscriber<msgs::nav_msgs::Odometry>(
                  "odom", QosProfile::kSensor,
                  [this](const msgs::nav_msgs::Odometry& msg) {
                    auto f = runtime::odometryFromMsg(msg);
                    std::lock_guard<std::mutex> lock(inboxMutex_);
                    if (!f) {
                      inbox_.refusals.push_back("odom: " + f.error());
                      return;
                    }
                    if (f->frame != params_.odom_frame) {
                      inbox_.refusals.push_back("odom: in frame '" + f->frame +
                                                "', which the planner cannot place "
                                                "(odom_frame is '" +
                                                params_.odom_frame + "')");
                      odomFrameHeard_ = f->frame;
                      return;
                    }
                    // Odometry already too old on arrival: the robot's clock is behind ours. (One ahead
                    // is let through: the robot sees our trajectories' stamps behind its clock and says so.)
                    if (const double age = wallSeconds() - f->stamp; age > params_.max_feedback_age_s) {
                      inbox_.refusals.push_back(fmt::format(
                          "odom: stamped {:.3f} s behind this computer's clock on arrival (limit {:.3f} s): "
                          "are the robot's and this computer's clocks synchronised?",
                          age, params_.max_feedback_age_s));
                      return;
                    }
                    const auto gate = odomGate_.check(f->state.x, f->state.y, f->state.theta, f->stamp);
                    if (!gate.reason.empty()) inbox_.refusals.push_back("odom: " + gate.reason);
                    if (gate.accepted()) inbox_.odom = *f;
                  }),
              odomSub_, "odom");
  // map -> odom, from this stack's localization or AMCL: with odometry it places the robot at 50 Hz, also
  // while AMCL publishes no pose (it does not while the robot stands still).
  if (params_.frame_id != params_.odom_frame) {
    err += created(p.createSubscriber<msgs::tf2_msgs::TFMessage>(
                       "tf", QosProfile::kSensor,
                       [this](const msgs::tf2_msgs::TFMessage& msg) {
                         auto t = runtime::findTransform(msg, params_.frame_id, params_.odom_frame);
                         if (!t) return;
                         std::lock_guard<std::mutex> lock(inboxMutex_);
                         if (!*t) {
                           inbox_.refusals.push_back("tf: " + t->error());
                         } else {
                           inbox_.mapToOdom = **t;
                         }
                       }),
                   tfSub_, "tf");
  }
  using PoseMsg = msgs::geometry_msgs::PoseWithCovarianceStamped;
  if (!params_.pose_topic.empty()) {
    err += created(p.createSubscriber<PoseMsg>(params_.pose_topic, QosProfile::kSensor,
                                               [this](const PoseMsg& msg) { onPose(msg, false); }),
                   poseSub_, "pose");
  }
  if (!params_.pose_alias_topic.empty() && params_.pose_alias_topic != params_.pose_topic) {
    err += created(p.createSubscriber<PoseMsg>(params_.pose_alias_topic, QosProfile::kSensor,
                                               [this](const PoseMsg& msg) { onPose(msg, true); }),
                   poseAliasSub_, "pose alias");
  }
  return failIfAny(err);
}

void PlannerNode::onPose(const msgs::geometry_msgs::PoseWithCovarianceStamped& msg, bool alias) {
  const std::string input = alias ? params_.pose_alias_topic : params_.pose_topic;
  auto e = poseFromMsg(msg);
  std::lock_guard<std::mutex> lock(inboxMutex_);
  const double arrival = steadySeconds();
  if (!alias) lastPrimaryPose_ = arrival;
  // The alias (AMCL) stands in only while the primary estimate is silent: two estimators must not alternate.
  if (alias && arrival - lastPrimaryPose_ < 1.0) return;
  if (!e) {
    inbox_.refusals.push_back(input + ": " + e.error());
    return;
  }
  const auto gate = poseGate_.check(e->pose.x, e->pose.y, e->pose.theta, e->stamp);
  if (!gate.reason.empty()) inbox_.refusals.push_back(input + ": " + gate.reason);
  if (!gate.accepted()) return;
  inbox_.pose = *e;
  if (inbox_.firstPoseArrival < 0.0) inbox_.firstPoseArrival = arrival;
}

void PlannerNode::noteRefusal(const std::string& input, const std::string& reason) {
  refusals_.note(input, reason);
}

void PlannerNode::takeGoal(const msgs::geometry_msgs::PoseStamped& msg, double now) {
  const std::uint64_t request = ++requests_;
  requestStamps_[request] = msg.header.stamp;
  while (requestStamps_.size() > 16) requestStamps_.erase(requestStamps_.begin());
  auto goal = goalFromMsg(msg, params_.exec.goal_radius, params_.frame_id);
  if (!goal) {
    exec_.refuseGoal(goal.error(), request);
    return;
  }
  spdlog::info("goal request {}: ({:.2f}, {:.2f}) radius {:.2f}", request, goal->x, goal->y, goal->radius);
  exec_.setGoal(*goal, request, now);
}

void PlannerNode::drainInbox(double now) {
  Inbox in;
  {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    std::swap(in, inbox_);
    updatePending_ = false;
  }
  if (in.odom) frames_.addOdometry(in.odom->stamp, in.odom->state);
  if (in.mapToOdom) frames_.setMapToOdom(in.mapToOdom->pose, in.mapToOdom->stamp);
  if (in.firstPoseArrival >= 0.0 && pendingPoseArrival_ < 0.0) pendingPoseArrival_ = in.firstPoseArrival;
  if (in.firstUpdateArrival >= 0.0 && pendingUpdateArrival_ < 0.0 && exec_.hasMap())
    pendingUpdateArrival_ = in.firstUpdateArrival;
  if (in.mapToOdom) lastTfMapToOdom_ = steadySeconds();
  if (in.pose && steadySeconds() - lastTfMapToOdom_ > kTfSilentS) {
    // No localization on tf: the pose estimate places the robot, composed with odometry at its stamp.
    if (const auto odom = frames_.odometryAt(in.pose->stamp, params_.max_feedback_age_s)) {
      frames_.setMapToOdom(core::mapToOdom(in.pose->pose, *odom), in.pose->stamp);
    }
  }
  if (in.map) {
    auto grid = gridFromMsg(*in.map);
    if (!grid) {
      noteRefusal("map", grid.error() + " (the map in force, if any, stays)");
    } else if (auto err = exec_.setMap(*grid); !err) {
      noteRefusal("map", err.error() + " (the map in force, if any, stays)");
    } else {
      spdlog::info("map: {}x{} cells at {} m", grid->width, grid->height, grid->resolution);
    }
  }
  for (const auto& u : in.updates) {
    auto err = checkUpdate(u);
    if (err) err = exec_.applyPatch(u.x, u.y, static_cast<int>(u.width), static_cast<int>(u.height), u.data);
    if (!err) {
      noteRefusal("map_updates", err.error());
    } else {
      ++mapUpdates_;
      spdlog::debug("map update {}x{} at ({}, {})", u.width, u.height, u.x, u.y);
    }
  }
  for (const auto& r : in.refusals) {
    const auto colon = r.find(": ");
    noteRefusal(r.substr(0, colon), r.substr(colon + 2));
  }
  for (const auto& g : in.goals) takeGoal(g, now);
}

void PlannerNode::publish(double now, const std::optional<core::Trajectory>& traj) {
  const ExecutiveStatus& status = exec_.status();
  if (status.refusedRequest > loggedRefusal_) {
    loggedRefusal_ = status.refusedRequest;
    noteRefusal("goal_pose",
                status.refusedReason + (status.planId != status.refusedRequest && status.planId > 0
                                            ? " (the goal in force stays)"
                                            : ""));
  }
  auto stampOf = [this](std::uint64_t request) {
    auto it = requestStamps_.find(request);
    return it == requestStamps_.end() ? msgs::builtin_interfaces::Time{} : it->second;
  };
  StatusExtras extras{stampOf(status.planId),
                      stampOf(status.refusedRequest),
                      refusals_.total(),
                      refusals_.last(),
                      refusals_.counts(),
                      cpuPercent(),
                      params_.plan_fraction / params_.cycle_hz};
  if (traj) {
    const auto msg = trajectoryToMsg(*traj, ++trajectoryId_, status.planId, params_.frame_id, wallSeconds());
    if (auto st = trajPub_->publish(msg); !st) {
      spdlog::error("trajectory not sent: {}", st.error());
    } else {
      // Capped as the simulator's figures are (29 h at 10 Hz): a node that runs for weeks must not grow.
      const double sent = steadySeconds();
      if (pendingPoseArrival_ >= 0.0 && poseToTrajectoryMs_.size() < (1u << 20))
        poseToTrajectoryMs_.push_back(1e3 * (sent - pendingPoseArrival_));
      if (pendingUpdateArrival_ >= 0.0 && updateToTrajectoryMs_.size() < (1u << 20)) {
        updateToTrajectoryMs_.push_back(1e3 * (sent - pendingUpdateArrival_));
        if (updateToTrajectoryMs_.back() > 1e3 / params_.cycle_hz) {
          spdlog::debug("a map update waited {:.0f} ms for the next trajectory (phase {}: {})",
                        updateToTrajectoryMs_.back(), toString(exec_.phase()), status.reason);
        }
      }
      pendingPoseArrival_ = pendingUpdateArrival_ = -1.0;
    }
    if (auto st = pathPub_->publish(pathToMsg(*traj, params_.frame_id)); !st) {
      badInput_.warn("path", "path not sent: " + st.error());
    }
  }
  if (auto st = statusPub_->publish(statusToMsg(status, now, extras)); !st) {
    badInput_.warn("status", "status not sent: " + st.error());
  }
}

Expected<RobotFeedback> PlannerNode::robotNow(double now) const {
  using R = Expected<RobotFeedback>;
  if (!frames_.hasOdometry()) {
    std::lock_guard<std::mutex> lock(inboxMutex_);
    if (!odomFrameHeard_.empty()) {
      return R::failure("odometry is in frame '" + odomFrameHeard_ +
                        "', which the planner cannot place (odom_frame '" + params_.odom_frame + "')");
    }
    return R::failure("no odometry yet (on " + odomSub_->topic() + ")");
  }
  if (const double age = now - frames_.odometryStamp(); age > params_.max_feedback_age_s) {
    return R::failure(
        fmt::format("odometry is stale ({:.2f} s old, limit {:.2f} s)", age, params_.max_feedback_age_s));
  }
  const auto s = frames_.latest();
  if (!s) {
    return R::failure(
        "no " + params_.frame_id + " -> " + params_.odom_frame +
        " transform yet (tf from a localization: this stack's or AMCL): the robot cannot be placed in " +
        params_.frame_id);
  }
  return RobotFeedback{*s, frames_.odometryStamp()};
}

// Once per goal and cause: a goal that does not plan says why in the log as well as in its status.
void PlannerNode::logTrouble() {
  using Code = ExecutiveStatus::Code;
  const ExecutiveStatus& st = exec_.status();
  auto starts = [&st](const std::string& prefix) { return st.reason.rfind(prefix, 0) == 0; };
  const bool trouble = st.code == Code::NoPath || st.code == Code::InvalidStart || starts("no edge leaves") ||
                       starts("an obstacle appeared at") || starts("no odometry") || starts("odometry is") ||
                       starts("no " + params_.frame_id + " -> ");
  if (!trouble) return;
  const std::string key = std::to_string(st.planId) + ":" + st.reason.substr(0, st.reason.find(" ("));
  if (key == loggedTrouble_) return;
  loggedTrouble_ = key;
  spdlog::warn("goal {}: {}", st.planId, st.reason);
}

// This thread's CPU over the last second (its share of one core): all the node's planning runs here.
double PlannerNode::cpuPercent() {
  const double wall = steadySeconds(), cpu = eval::threadCpuSeconds();
  cpuWindow_.emplace_back(wall, cpu);
  while (cpuWindow_.size() > 2 && wall - cpuWindow_[1].first >= 1.0) cpuWindow_.erase(cpuWindow_.begin());
  const auto& [w0, c0] = cpuWindow_.front();
  return wall - w0 > 1e-3 ? 100.0 * (cpu - c0) / (wall - w0) : 0.0;
}

// One executive cycle (Algorithm II, then growth until stopAt when `improve`), and what it sends.
void PlannerNode::planCycle(std::chrono::steady_clock::time_point stopAt, bool improve) {
  using Clock = std::chrono::steady_clock;
  const double now = wallSeconds();
  drainInbox(now);
  std::optional<RobotFeedback> feedback;
  if (auto placed = robotNow(now)) {
    feedback = *placed;
  } else {
    exec_.noRobot(placed.error());
  }
  // How the localization moved the robot since the last cycle (TranslateTree in the executive): the change of
  // where the odometry's latest pose is placed. map -> odom also changes as it makes up for the odometry's
  // drift, and that moves no placement; only the change at the robot does.
  std::optional<Correction> correction;
  if (const auto& t = frames_.mapToOdom(); t && frames_.odometry()) {
    if (appliedMapToOdom_) {
      const core::Pose2 odom = core::poseOf(*frames_.odometry());
      const core::Pose2 before = core::compose(*appliedMapToOdom_, odom), after = core::compose(*t, odom);
      correction = Correction{core::compose(after, core::inverse(before))};
    }
    appliedMapToOdom_ = *t;
  }
  const core::StopPredicate stop = [stopAt] { return Clock::now() >= stopAt || runtime::stopRequested(); };
  const auto traj = exec_.cycle(now, feedback, correction, stop);
  publish(wallSeconds(), traj);
  // Growth gives way to a map update: the repair cycle in run() sends the repaired trajectory at once.
  const core::StopPredicate growUntil = [this, &stop] { return stop() || updatePending_.load(); };
  if (improve) exec_.improve(now, growUntil);
}

int PlannerNode::run() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / params_.cycle_hz));
  // The growth budget: the trees grow for plan_fraction of each cycle, then the thread sleeps. Growth is
  // what makes the trajectory better; the rest of the cycle is left to the machine (see README).
  const auto budget =
      std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 * params_.plan_fraction / params_.cycle_hz));
  const auto treesPeriod =
      params_.trees_rate_hz > 0.0
          ? std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / params_.trees_rate_hz))
          : std::chrono::nanoseconds::max();
  spdlog::info("planner ready: {} Hz, seed {}, growth budget {:.0f} ms a cycle", params_.cycle_hz,
               exec_.seed(), 1e3 * params_.plan_fraction / params_.cycle_hz);
  auto next = Clock::now();
  auto nextTrees = next;
  Phase lastPhase = exec_.phase();
  const double wall0 = steadySeconds(), cpu0 = eval::threadCpuSeconds();
  bool stopped = false;
  while (!stopped && !runtime::stopRequested()) {
    const auto cycleStart = Clock::now();
    planCycle(cycleStart + budget, true);
    if (exec_.phase() != lastPhase) {
      spdlog::info("phase: {} ({})", toString(exec_.phase()), exec_.status().reason);
      lastPhase = exec_.phase();
    }
    logTrouble();
    if (treesPeriod != std::chrono::nanoseconds::max() && Clock::now() >= nextTrees && exec_.hasMap()) {
      nextTrees = Clock::now() + treesPeriod;
      const auto trees = treesToMsg(exec_.trees(), exec_.status().planId, params_.frame_id, wallSeconds(),
                                    static_cast<std::size_t>(params_.trees_max_edge_points));
      if (auto st = treesPub_->publish(trees); !st) badInput_.warn("trees", "trees not sent: " + st.error());
    }
    next += period;
    if (Clock::now() > next + 5 * period) next = Clock::now();
    // Between cycles: a map update wakes the thread, and the repaired trajectory goes out at once (the
    // patch deletes the colliding nodes and reconnects the orphans; no growth, the cycle keeps its cadence).
    while (!runtime::stopRequested()) {
      if (updatePending_) {
        planCycle(Clock::now(), false);
        continue;
      }
      if (Clock::now() >= next) break;
      if (!runtime::sleepUntil(next, updatePending_)) stopped = true;
    }
  }
  cpuSum_ = eval::threadCpuSeconds() - cpu0;
  cpuWall_ = steadySeconds() - wall0;
  spdlog::info(
      "planner summary {{\"pose_to_trajectory_p50_ms\": {:.2f}, \"pose_to_trajectory_p99_ms\": {:.2f}, "
      "\"samples\": {}, \"map_update_to_trajectory_p50_ms\": {:.2f}, \"map_update_to_trajectory_p95_ms\": "
      "{:.2f}, \"map_update_samples\": {}, \"map_updates\": {}, \"cpu_percent\": {:.1f}}}",
      quantile(poseToTrajectoryMs_, 50), quantile(poseToTrajectoryMs_, 99), poseToTrajectoryMs_.size(),
      quantile(updateToTrajectoryMs_, 50), quantile(updateToTrajectoryMs_, 95), updateToTrajectoryMs_.size(),
      mapUpdates_, cpuWall_ > 0.0 ? 100.0 * cpuSum_ / cpuWall_ : 0.0);
  spdlog::info("planner stopping");
  return 0;
}

}  // namespace dtrrt::planner
