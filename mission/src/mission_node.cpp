#include "mission_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "dtrrt/atomic_file.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/eval/lower_bound.hpp"
#include "dtrrt/eval/svg.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "mission_adapter.hpp"

namespace dtrrt::mission {
namespace {

using runtime::wallSeconds;

template <typename T>
std::shared_ptr<void> keep(Expected<std::unique_ptr<T>>&& r, std::string& err, const char* what) {
  if (!r) {
    err += std::string(what) + ": " + r.error() + "; ";
    return nullptr;
  }
  return std::shared_ptr<T>(std::move(r).value());
}

}  // namespace

Expected<std::unique_ptr<MissionNode>> MissionNode::create(const MissionParams& params,
                                                           const transport::TransportOptions& transport) {
  using R = Expected<std::unique_ptr<MissionNode>>;
  auto loaded = core::loadRobotLimits(params.robot_file);
  if (!loaded) return R::failure(loaded.error());
  const core::RobotLimits limits = *loaded;
  std::unique_ptr<MissionNode> node(new MissionNode(params, limits));
  if (auto err = node->connect(transport); !err) return R::failure(err.error());
  return node;
}

MissionNode::MissionNode(MissionParams params, core::RobotLimits limits)
    : params_(std::move(params)),
      limits_(limits),
      goal_{params_.goal_x, params_.goal_y, params_.goal_radius} {}

Expected<void> MissionNode::connect(const transport::TransportOptions& transport) {
  auto participant = transport::Participant::create(transport);
  if (!participant) return Error{"DDS participant: " + participant.error()};
  participant_ = std::move(participant.value());
  auto& p = *participant_;
  using transport::QosProfile;
  auto goal = p.createPublisher<msgs::geometry_msgs::PoseStamped>("goal_pose", QosProfile::kGoal);
  if (!goal) return Error{"goal_pose: " + goal.error()};
  goalPub_ = std::move(goal.value());

  std::string err;
  auto into = [this](auto member) {
    return [this, member](const auto& msg) {
      std::lock_guard<std::mutex> lock(mutex_);
      inbox_.*member = msg;
    };
  };
  using namespace msgs;
  subscriptions_.push_back(keep(p.createSubscriber<nav_msgs::Odometry>(
                                    params_.robot_topic, QosProfile::kSensor,
                                    [this](const nav_msgs::Odometry& msg) {
                                      const auto& pose = msg.pose.pose;
                                      const auto yaw = runtime::unitYaw(pose.orientation);
                                      std::string bad = yaw.error();
                                      std::lock_guard<std::mutex> lock(mutex_);
                                      if (yaw) {
                                        const auto gate =
                                            odomGate_.check(pose.position.x, pose.position.y, *yaw,
                                                            runtime::toSeconds(msg.header.stamp));
                                        if (!gate.accepted()) bad = gate.reason;
                                      }
                                      if (!bad.empty()) {
                                        refusals_.warn("robot", params_.robot_topic + " ignored: " + bad);
                                        return;
                                      }
                                      inbox_.odom = msg;
                                    }),
                                err, "odom"));
  subscriptions_.push_back(keep(p.createSubscriber<dtrrt_msgs::SimStatus>(
                                    "sim_status", QosProfile::kSensor,
                                    std::function<void(const dtrrt_msgs::SimStatus&)>(into(&Latest::sim))),
                                err, "sim_status"));
  subscriptions_.push_back(
      keep(p.createSubscriber<dtrrt_msgs::ControllerStatus>(
               "controller_status", QosProfile::kSensor,
               std::function<void(const dtrrt_msgs::ControllerStatus&)>(into(&Latest::controller))),
           err, "controller_status"));
  subscriptions_.push_back(
      keep(p.createSubscriber<dtrrt_msgs::PlannerStatus>(
               "planner_status", QosProfile::kCommand,
               std::function<void(const dtrrt_msgs::PlannerStatus&)>(into(&Latest::planner))),
           err, "planner_status"));
  subscriptions_.push_back(
      keep(p.createSubscriber<dtrrt_msgs::PlannerTrees>(
               "planner_trees", QosProfile::kMap,
               std::function<void(const dtrrt_msgs::PlannerTrees&)>(into(&Latest::trees))),
           err, "planner_trees"));
  subscriptions_.push_back(
      keep(p.createSubscriber<dtrrt_msgs::Trajectory>("trajectory", QosProfile::kTrajectory,
                                                      [this](const dtrrt_msgs::Trajectory& msg) {
                                                        std::lock_guard<std::mutex> lock(mutex_);
                                                        inbox_.trajectory = msg;
                                                        ++trajectories_;
                                                      }),
           err, "trajectory"));
  subscriptions_.push_back(keep(
      p.createSubscriber<nav_msgs::OccupancyGrid>(
          "map", QosProfile::kMap, std::function<void(const nav_msgs::OccupancyGrid&)>(into(&Latest::map))),
      err, "map"));
  transport::QosSettings updatesQos = transport::readerQos(QosProfile::kMap);
  updatesQos.depth = 64;
  subscriptions_.push_back(keep(
      p.createSubscriber<map_msgs::OccupancyGridUpdate>("map_updates", updatesQos,
                                                        [this](const map_msgs::OccupancyGridUpdate& msg) {
                                                          std::lock_guard<std::mutex> lock(mutex_);
                                                          inbox_.updates.push_back(msg);
                                                        }),
      err, "map_updates"));
  return failIfAny(err);
}

void MissionNode::absorb(double now) {
  Latest in;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::swap(in, inbox_);
  }
  if (in.map) {
    if (auto g = gridFromMsg(*in.map)) {
      grid_ = *g;
      if (!staticGrid_) staticGrid_ = *g;
    }
  }
  for (const auto& u : in.updates) {
    if (grid_) (void)applyUpdate(*grid_, u);
  }
  if (in.sim) latest_.sim = in.sim;
  if (in.controller) latest_.controller = in.controller;
  if (in.planner) {
    latest_.planner = in.planner;
    plannerCpuMax_ = std::max(plannerCpuMax_, in.planner->cpu_percent);
  }
  if (in.trees) latest_.trees = in.trees;
  if (in.trajectory) latest_.trajectory = in.trajectory;
  if (!in.odom) return;
  latest_.odom = in.odom;
  const auto& pose = in.odom->pose.pose;
  const core::Point2 p{pose.position.x, pose.position.y};
  if (!start_) start_ = core::Pose2{p.x, p.y, runtime::yawOf(pose.orientation)};
  if (executed_.empty() || std::hypot(p.x - executed_.back().x, p.y - executed_.back().y) > 0.02) {
    executed_.push_back(p);
  }
  if (motionTime_ < 0.0 && std::abs(in.odom->twist.twist.linear.x) > 0.01) motionTime_ = now;
  if (reachTime_ < 0.0 && goal_.contains(p.x, p.y)) {
    reachTime_ = now;
    spdlog::info("goal region entered after {:.2f} s of travel", now - std::max(motionTime_, startTime_));
  }
}

void MissionNode::printProgress(double now) const {
  std::string robot = "no robot pose yet";
  if (latest_.odom) {
    const auto& o = *latest_.odom;
    const double d = std::hypot(o.pose.pose.position.x - goal_.x, o.pose.pose.position.y - goal_.y);
    robot = fmt::format("distance to goal {:5.2f} m | speed {:4.2f} m/s", d, o.twist.twist.linear.x);
  }
  std::string planner = "no planner status yet";
  if (latest_.planner) {
    const auto& s = *latest_.planner;
    planner =
        fmt::format("planner {} | replans {} | first plan {} | best {} | nodes {}/{}", statusName(s.status),
                    s.replans, s.plan_time_s >= 0 ? fmt::format("{:.3f} s", s.plan_time_s) : std::string("-"),
                    s.best_cost_s >= 0 ? fmt::format("{:.1f} s", s.best_cost_s) : std::string("-"),
                    s.workspace_nodes, s.state_nodes);
  }
  std::string sim;
  if (latest_.controller) sim = fmt::format(" | robot {}", latest_.controller->reason);
  spdlog::info("[{:6.1f} s] {} | {}{}", now - startTime_, robot, planner, sim);
}

void MissionNode::writePicture() const {
  if (params_.svg_file.empty()) return;
  eval::SvgScene scene;
  const core::TreeView trees = latest_.trees ? treesFromMsg(*latest_.trees) : core::TreeView{};
  const core::Trajectory traj =
      latest_.trajectory ? trajectoryFromMsg(*latest_.trajectory) : core::Trajectory{};
  if (grid_) scene.grid = &*grid_;
  if (latest_.trees) scene.trees = &trees;
  if (latest_.trajectory) scene.trajectory = &traj;
  scene.executed = executed_;
  scene.lowerBoundPath = lowerBoundPath_;
  scene.start = start_;
  scene.goal = goal_;
  scene.robotRadius = limits_.radius;
  scene.title = "dtrrt demo: executed path (orange) over the planner's final trees";
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(params_.svg_file).parent_path(), ec);
  if (auto err = eval::writeSvg(params_.svg_file, scene); !err) {
    spdlog::error("{}", err.error());
  } else {
    spdlog::info("picture written to {}", params_.svg_file);
  }
}

int MissionNode::finish(double now, const std::string& outcome, int code) {
  const auto& sim = latest_.sim;
  const auto& pl = latest_.planner;
  const double travel = reachTime_ >= 0.0 ? reachTime_ - std::max(motionTime_, startTime_) : -1.0;
  const int collisions = sim ? static_cast<int>(sim->collisions) : -1;
  const double clearance = sim ? sim->min_clearance : -1.0;
  if (code == kReached && collisions > 0) code = kFailed;
  const std::string json = fmt::format(
      R"({{"arrived": {}, "outcome": "{}", "travel_time_s": {:.3f}, "lower_bound_s": {:.3f}, "ratio": {:.3f}, )"
      R"("min_clearance_m": {:.3f}, "collisions": {}, "first_plan_time_s": {:.3f}, "replans": {}, )"
      R"("trajectories_received": {}, "planner_status": "{}", "planner_reason": "{}", "elapsed_s": {:.2f}, )"
      R"("planner_cpu_percent_max": {:.1f}, "planner_growth_budget_s": {:.4f}}})",
      code == kReached, outcome, travel, lowerBound_,
      lowerBound_ > 0 && travel > 0 ? travel / lowerBound_ : -1.0, clearance, collisions,
      pl ? pl->plan_time_s : -1.0, pl ? pl->replans : 0, trajectories_, pl ? statusName(pl->status) : "none",
      pl ? pl->reason : "", now - startTime_, plannerCpuMax_, pl ? pl->growth_budget_s : -1.0);
  spdlog::info("------------------------------------------------------------------");
  if (code == kReached) {
    spdlog::info("SUMMARY: goal reached in {:.2f} s of travel (lower bound {:.2f} s, ratio {:.2f})", travel,
                 lowerBound_, lowerBound_ > 0 ? travel / lowerBound_ : -1.0);
  } else {
    spdlog::info("SUMMARY: FAILED: {}", outcome);
  }
  spdlog::info("SUMMARY: minimum clearance {:.3f} m, collisions {}", clearance, collisions);
  if (pl) {
    spdlog::info("SUMMARY: first plan {:.3f} s, replans {}, trajectories {}, last planner status: {} ({})",
                 pl->plan_time_s, pl->replans, trajectories_, statusName(pl->status), pl->reason);
  }
  spdlog::info("SUMMARY-JSON {}", json);
  writePicture();
  if (auto written = writeSummaryFile(params_.summary_file, json); !written) {
    spdlog::error("summary: {}", written.error());
  }
  return code;
}

int MissionNode::run() {
  using Clock = std::chrono::steady_clock;
  startTime_ = wallSeconds();
  // The goal goes out once the robot is heard, so that the start pose, the lower bound and the travel time
  // are measured from where the robot really starts.
  spdlog::info("mission ready: goal ({:.2f}, {:.2f}) radius {:.2f}; waiting for the robot", goal_.x, goal_.y,
               goal_.radius);
  auto goalMsg = goalToMsg(params_.goal_x, params_.goal_y, params_.goal_theta, params_.frame_id);
  // Planners read goal_pose volatile (so that rviz2's volatile writer matches), so a planner that the writer
  // has not matched yet would miss the goal: wait for as many as asked for.
  const int wanted = params_.send_goal ? params_.goal_subscribers : 0;
  bool waitedForMatch = false;
  for (auto waitUntil = Clock::now() + std::chrono::seconds(15); !runtime::stopRequested();) {
    absorb(wallSeconds());
    const bool matched = goalPub_->matchedCount() >= wanted;
    if ((latest_.odom && matched) || Clock::now() > waitUntil) break;
    waitedForMatch = waitedForMatch || !matched;
    runtime::sleepUntil(Clock::now() + std::chrono::milliseconds(20));
  }
  if (!latest_.odom) spdlog::warn("no {} after 15 s: sending the goal anyway", params_.robot_topic);
  if (goalPub_->matchedCount() < wanted) {
    spdlog::warn("{} of {} goal_pose readers matched after 15 s: sending the goal anyway",
                 goalPub_->matchedCount(), wanted);
  } else if (waitedForMatch) {
    // The match is seen on this side first; give the reader's side a moment to match the writer back.
    runtime::sleepUntil(Clock::now() + std::chrono::milliseconds(300));
  }
  goalMsg.header.stamp = runtime::wallNow();
  startTime_ = wallSeconds();
  if (!params_.send_goal) {
    spdlog::info("watching for arrival; the goal comes from elsewhere");
  } else if (auto st = goalPub_->publish(goalMsg); !st) {
    spdlog::error("goal not sent: {}", st.error());
  } else {
    spdlog::info("goal sent");
  }
  double nextProgress = startTime_ + params_.progress_period_s;
  double nextGoal = params_.goal_repeat_s > 0 ? startTime_ + params_.goal_repeat_s : 1e300;
  auto next = Clock::now();
  while (!runtime::stopRequested()) {
    next += std::chrono::milliseconds(50);
    if (!runtime::sleepUntil(next)) break;
    const double now = wallSeconds();
    absorb(now);
    if (lowerBound_ < 0.0 && staticGrid_ && start_) {
      const core::DistanceField field(*staticGrid_);
      const auto lb = eval::lowerBound(field, {start_->x, start_->y}, goal_, limits_.radius, limits_.maxV,
                                       limits_.maxAccel);
      lowerBound_ = lb.status == eval::LowerBoundStatus::Ok ? lb.time : 0.0;
      lowerBoundPath_ = lb.path;
      spdlog::info("lower bound on travel time: {:.2f} s ({})", lb.time, eval::toString(lb.status));
    }
    if (params_.send_goal && now >= nextGoal) {
      (void)goalPub_->publish(goalMsg);
      nextGoal += params_.goal_repeat_s;
    }
    if (now >= nextProgress) {
      printProgress(now);
      nextProgress += params_.progress_period_s;
    }
    if (params_.send_goal && latest_.planner) {
      const auto& pl = *latest_.planner;
      if (pl.refused_goal_stamp == goalMsg.header.stamp) {
        spdlog::warn("the planner refused the goal: {}", pl.refused_goal_reason);
        return finish(now, "goal refused: " + pl.refused_goal_reason, kRejected);
      }
      if (pl.goal_stamp == goalMsg.header.stamp &&
          pl.status == msgs::dtrrt_msgs::PlannerStatus::kInvalidStart) {
        spdlog::warn("the planner cannot start: {}", pl.reason);
        return finish(now, "goal refused: " + pl.reason, kRejected);
      }
    }
    // Reached means at rest in the goal region: entering it at speed and stopping outside does not count.
    if (reachTime_ >= 0.0 && latest_.odom) {
      const auto& o = *latest_.odom;
      const bool atRest = std::abs(o.twist.twist.linear.x) < 0.01 && std::abs(o.twist.twist.angular.z) < 0.01;
      if (atRest && goal_.contains(o.pose.pose.position.x, o.pose.pose.position.y)) {
        return finish(now, "at rest in the goal region", kReached);
      }
    }
    if (now - startTime_ > params_.timeout_s) {
      return finish(now, fmt::format("timeout after {:.0f} s", params_.timeout_s), kFailed);
    }
  }
  return finish(wallSeconds(), "interrupted", kFailed);
}

}  // namespace dtrrt::mission
