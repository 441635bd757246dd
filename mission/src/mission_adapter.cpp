#include "mission_adapter.hpp"

#include <cmath>

#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::mission {

core::TreeView treesFromMsg(const msgs::dtrrt_msgs::PlannerTrees& msg) {
  core::TreeView view;
  view.workspace.reserve(msg.workspace_nodes.size());
  for (const auto& w : msg.workspace_nodes) {
    core::TreeView::WorkspaceNode n;
    n.q = {w.x, w.y};
    n.parent = w.parent;
    n.type = w.type == msgs::dtrrt_msgs::WorkspaceNode::kStop ? core::NodeType::Stop : core::NodeType::Move;
    view.workspace.push_back(n);
  }
  view.states.reserve(msg.state_nodes.size());
  for (const auto& s : msg.state_nodes) {
    core::TreeView::StateNode n;
    n.x = {s.x, s.y, s.theta, s.v, 0.0};
    n.parent = s.parent;
    n.cost = s.cost;
    const std::size_t end =
        std::min<std::size_t>(msg.edge_points.size(), std::size_t{s.edge_begin} + s.edge_count);
    for (std::size_t k = s.edge_begin; k < end; ++k) {
      n.edge.push_back({msg.edge_points[k].x, msg.edge_points[k].y, 0.0, 0.0, 0.0});
    }
    if (s.parent < 0 && view.root < 0) view.root = static_cast<int>(view.states.size());
    view.states.push_back(std::move(n));
  }
  return view;
}

core::Trajectory trajectoryFromMsg(const msgs::dtrrt_msgs::Trajectory& msg) {
  core::Trajectory t;
  const double t0 = toSeconds(msg.header.stamp);
  for (const auto& p : msg.points) t.points.push_back({t0 + p.t, p.x, p.y, p.theta, p.v, p.omega});
  return t;
}

msgs::geometry_msgs::PoseStamped goalToMsg(double x, double y, double theta, const std::string& frame) {
  msgs::geometry_msgs::PoseStamped g;
  g.header.frame_id = frame;
  g.header.stamp = runtime::wallNow();
  g.pose.position.x = x;
  g.pose.position.y = y;
  g.pose.orientation = runtime::quaternionFromYaw(std::isfinite(theta) ? theta : 0.0);
  return g;
}

const char* statusName(std::uint8_t code) {
  using C = msgs::dtrrt_msgs::PlannerStatus;
  switch (code) {
    case C::kIdle:
      return "idle";
    case C::kPlanning:
      return "planning";
    case C::kPathFound:
      return "path found";
    case C::kPartial:
      return "partial";
    case C::kGoalReached:
      return "goal reached";
    case C::kNoPath:
      return "no path";
    case C::kInvalidGoal:
      return "invalid goal";
    case C::kInvalidStart:
      return "invalid start";
    case C::kNoMap:
      return "no map";
    case C::kError:
      return "error";
  }
  return "?";
}

}  // namespace dtrrt::mission
