#include "planner_adapter.hpp"

#include <cmath>

#include "dtrrt/runtime/frame_msgs.hpp"
#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::planner {
Expected<core::Goal> goalFromMsg(const msgs::geometry_msgs::PoseStamped& msg, double radius,
                                 const std::string& frame) {
  using R = Expected<core::Goal>;
  if (!isFinite(msg.pose)) return R::failure("goal pose holds a NaN or infinite value");
  if (auto yaw = runtime::unitYaw(msg.pose.orientation); !yaw) return R::failure("goal " + yaw.error());
  if (!msg.header.frame_id.empty() && msg.header.frame_id != frame) {
    return R::failure("goal is in frame '" + msg.header.frame_id + "', the planner plans in '" + frame + "'");
  }
  return core::Goal{msg.pose.position.x, msg.pose.position.y, radius};
}

Expected<RobotFeedback> feedbackFromMsg(const msgs::nav_msgs::Odometry& msg) {
  auto r = runtime::odometryFromMsg(msg);
  if (!r) return Expected<RobotFeedback>::failure(r.error());
  return RobotFeedback{r->state, r->stamp};
}

Expected<runtime::StampedPose> poseFromMsg(const msgs::geometry_msgs::PoseWithCovarianceStamped& msg) {
  using R = Expected<runtime::StampedPose>;
  if (!isFinite(msg.pose.pose)) return R::failure("pose holds a NaN or infinite value");
  const auto yaw = runtime::unitYaw(msg.pose.pose.orientation);
  if (!yaw) return R::failure("pose " + yaw.error());
  return runtime::StampedPose{{msg.pose.pose.position.x, msg.pose.pose.position.y, *yaw},
                              toSeconds(msg.header.stamp)};
}

msgs::dtrrt_msgs::Trajectory trajectoryToMsg(const core::Trajectory& traj, std::uint64_t id,
                                             std::uint64_t planId, const std::string& frame, double sentAt) {
  msgs::dtrrt_msgs::Trajectory msg;
  msg.id = id;
  msg.plan_id = planId;
  msg.header.frame_id = frame;
  msg.header.stamp = toStamp(sentAt);
  if (traj.points.empty()) return msg;
  const double stamp = toSeconds(msg.header.stamp);  // rounded to the nanosecond, as the receiver sees it
  msg.points.reserve(traj.points.size());
  for (const auto& p : traj.points) msg.points.push_back({p.t - stamp, p.x, p.y, p.theta, p.v, p.omega});
  return msg;
}

msgs::nav_msgs::Path pathToMsg(const core::Trajectory& traj, const std::string& frame) {
  msgs::nav_msgs::Path path;
  path.header.frame_id = frame;
  if (!traj.points.empty()) path.header.stamp = toStamp(traj.points.front().t);
  for (const auto& p : traj.points) {
    msgs::geometry_msgs::PoseStamped ps;
    ps.header.frame_id = frame;
    ps.header.stamp = toStamp(p.t);
    ps.pose.position.x = p.x;
    ps.pose.position.y = p.y;
    ps.pose.orientation = runtime::quaternionFromYaw(p.theta);
    path.poses.push_back(ps);
  }
  return path;
}

msgs::dtrrt_msgs::PlannerTrees treesToMsg(const core::TreeView& view, std::uint64_t planId,
                                          const std::string& frame, double stamp, std::size_t maxEdgePoints) {
  msgs::dtrrt_msgs::PlannerTrees msg;
  msg.header.frame_id = frame;
  msg.header.stamp = toStamp(stamp);
  msg.plan_id = planId;
  msg.workspace_nodes.reserve(view.workspace.size());
  for (const auto& w : view.workspace) {
    msg.workspace_nodes.push_back({static_cast<float>(w.q.x), static_cast<float>(w.q.y), w.parent,
                                   w.type == core::NodeType::Stop ? msgs::dtrrt_msgs::WorkspaceNode::kStop
                                                                  : msgs::dtrrt_msgs::WorkspaceNode::kMove});
  }
  std::size_t total = 0;
  for (const auto& s : view.states) total += s.edge.size();
  const std::size_t every =
      std::max<std::size_t>(1, (total + maxEdgePoints - 1) / std::max<std::size_t>(1, maxEdgePoints));
  msg.state_nodes.reserve(view.states.size());
  for (const auto& s : view.states) {
    msgs::dtrrt_msgs::StateNode n;
    n.x = static_cast<float>(s.x.x);
    n.y = static_cast<float>(s.x.y);
    n.theta = static_cast<float>(s.x.theta);
    n.v = static_cast<float>(s.x.v);
    n.cost = static_cast<float>(s.cost);
    n.parent = s.parent;
    n.edge_begin = static_cast<std::uint32_t>(msg.edge_points.size());
    for (std::size_t k = 0; k < s.edge.size(); ++k) {
      if (k % every == 0 || k + 1 == s.edge.size()) {
        msg.edge_points.push_back({static_cast<float>(s.edge[k].x), static_cast<float>(s.edge[k].y)});
      }
    }
    n.edge_count = static_cast<std::uint32_t>(msg.edge_points.size()) - n.edge_begin;
    msg.state_nodes.push_back(n);
  }
  return msg;
}

msgs::dtrrt_msgs::PlannerStatus statusToMsg(const ExecutiveStatus& s, double stamp,
                                            const StatusExtras& extras) {
  using C = msgs::dtrrt_msgs::PlannerStatus;
  msgs::dtrrt_msgs::PlannerStatus msg;
  msg.header.stamp = toStamp(stamp);
  msg.plan_id = s.planId;
  switch (s.code) {
    case ExecutiveStatus::Code::Idle:
      msg.status = C::kIdle;
      break;
    case ExecutiveStatus::Code::Planning:
      msg.status = C::kPlanning;
      break;
    case ExecutiveStatus::Code::PathFound:
      msg.status = C::kPathFound;
      break;
    case ExecutiveStatus::Code::Partial:
      msg.status = C::kPartial;
      break;
    case ExecutiveStatus::Code::GoalReached:
      msg.status = C::kGoalReached;
      break;
    case ExecutiveStatus::Code::NoPath:
      msg.status = C::kNoPath;
      break;
    case ExecutiveStatus::Code::InvalidGoal:
      msg.status = C::kInvalidGoal;
      break;
    case ExecutiveStatus::Code::InvalidStart:
      msg.status = C::kInvalidStart;
      break;
    case ExecutiveStatus::Code::NoMap:
      msg.status = C::kNoMap;
      break;
  }
  msg.reason = s.reason.substr(0, 1023);
  msg.goal_reached = s.goalReached;
  msg.plan_time_s = s.planTime;
  msg.elapsed_s = s.elapsed;
  msg.iterations = s.iterations;
  msg.workspace_nodes = static_cast<std::uint32_t>(s.workspaceNodes);
  msg.state_nodes = static_cast<std::uint32_t>(s.stateNodes);
  msg.best_cost_s = s.bestCost;
  msg.cpu_percent = extras.cpuPercent;
  msg.growth_budget_s = extras.growthBudgetS;
  msg.replans = s.replans;
  msg.goal_stamp = extras.goalStamp;
  msg.refused_inputs = extras.refusedInputs;
  msg.last_refusal = extras.lastRefusal.substr(0, 255);
  msg.refusals = extras.refusals;
  msg.refused_goal_stamp = extras.refusedGoalStamp;
  msg.refused_goal_reason = s.refusedReason.substr(0, 255);
  return msg;
}

}  // namespace dtrrt::planner
