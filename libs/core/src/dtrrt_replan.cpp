// DT-RRT Algorithm II (UpdateTargetTrajectory): TranslateTree, FindTrajectory, BranchingTree, GetTrajectory.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dtrrt/core/dtrrt.hpp"

namespace dtrrt::core {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

PlanStatus DtRrtPlanner::setGoal(const Goal& goal) {
  if (!field_) return PlanStatus::NoMap;
  if (!hasProblem_) return PlanStatus::NoProblem;
  PlanRequest r{xnodes_[root_].x, goal};
  std::string message;
  const PlanStatus status = checkRequest(r, *field_, limits_, message);
  if (status != PlanStatus::Accepted && status != PlanStatus::StartInCollision) return status;
  goal_ = goal;
  findGoalTarget(goal_, *field_, limits_, goalTarget_);
  ++treeEpoch_;
  bestGoalNode_ = -1;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    if (xnodes_[k].alive) updateArrival(static_cast<int>(k));
  }
  return PlanStatus::Accepted;
}

void DtRrtPlanner::translateTree(const State& current) {
  if (!hasProblem_) return;
  const State r = xnodes_[root_].x;
  const double dth = wrapAngle(current.theta - r.theta);
  if (std::abs(current.x - r.x) < 1e-9 && std::abs(current.y - r.y) < 1e-9 && std::abs(dth) < 1e-9) return;
  const double c = std::cos(dth), s = std::sin(dth);
  auto move = [&](double& x, double& y) {
    const double dx = x - r.x, dy = y - r.y;
    x = current.x + c * dx - s * dy;
    y = current.y + s * dx + c * dy;
  };
  for (auto& w : wnodes_) move(w.q.x, w.q.y);
  for (auto& n : xnodes_) {
    if (!n.alive) continue;
    move(n.x.x, n.x.y);
    n.x.theta = wrapAngle(n.x.theta + dth);
    for (State& e : n.edge) {
      move(e.x, e.y);
      e.theta = wrapAngle(e.theta + dth);
    }
  }
  index_->clear();
  for (std::size_t k = 0; k < wnodes_.size(); ++k) {
    index_->add(wnodes_[k].q);
    if (!wnodes_[k].alive) index_->remove(k);
  }
  bestGoalNode_ = -1;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    if (xnodes_[k].alive) updateArrival(static_cast<int>(k));
  }
  mapDirty_ = true;  // the moved trees are re-checked against the map
}

int DtRrtPlanner::findTrajectory() {
  prepareForPlanning();  // deletes the nodes that collide on the current map, with their descendants
  if (bestGoalNode_ >= 0) return bestGoalNode_;
  int target = -1;
  double best = kInf;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    if (!xnodes_[k].alive) continue;
    const double d = std::hypot(xnodes_[k].x.x - goal_.x, xnodes_[k].x.y - goal_.y);
    if (d < best) {
      best = d;
      target = static_cast<int>(k);
    }
  }
  return target;
}

// Splits every root edge into pieces of segmentLength (arc length), each ending at a state that can stop
// safely.
void DtRrtPlanner::segmentRootEdges() {
  const double dt = params_.controlCycle;
  const std::vector<int> rootChildren = xnodes_[root_].children;
  for (const int child : rootChildren) {
    int parent = root_;
    while (true) {
      const std::vector<State>& e = xnodes_[child].edge;
      const State* from = &xnodes_[parent].x;
      double arc = 0.0;
      std::size_t split = e.size();
      for (std::size_t k = 0; k + 1 < e.size(); ++k) {
        arc += 0.5 * (from->v + e[k].v) * dt;
        from = &e[k];
        if (arc >= params_.segmentLength && checker_->canStopSafely(e[k])) {
          split = k;
          break;
        }
      }
      if (split >= e.size()) break;
      const int m = splitStateNode(child, split);
      parent = m;
    }
  }
}

// Splits `child`'s edge after state `split`: a new node ends there (it must be able to stop safely) and
// `child` keeps the rest of the edge, so no trajectory changes.
int DtRrtPlanner::splitStateNode(int child, std::size_t split) {
  const double dt = params_.controlCycle;
  const int parent = xnodes_[child].parent;
  std::vector<State>& e = xnodes_[child].edge;
  std::vector<State> head(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(split) + 1);
  std::vector<State> tail(e.begin() + static_cast<std::ptrdiff_t>(split) + 1, e.end());
  const State mid = head.back();
  const int w = newWorkspaceNode({mid.x, mid.y}, xnodes_[parent].wnode,
                                 isStopped(mid) ? NodeType::Stop : NodeType::Move);
  const double cost = xnodes_[parent].cost + static_cast<double>(head.size()) * dt;
  const int m = newStateNode(parent, std::move(head), cost, w);
  wnodes_[w].state = m;
  detachChild(parent, child);
  XNode& cn = xnodes_[child];
  cn.edge = std::move(tail);
  cn.parent = m;
  xnodes_[m].children.push_back(child);
  updateArrival(m);
  updateArrival(child);
  return m;
}

// The child of the root on the way to the target becomes the new root; what does not stem from it is pruned.
int DtRrtPlanner::branchingTree(int target, Trajectory& committed) {
  ++treeEpoch_;
  segmentRootEdges();
  int newRoot = target;
  while (xnodes_[newRoot].parent != root_) newRoot = xnodes_[newRoot].parent;
  committed = getTrajectory(newRoot, root_, 0.0);
  std::vector<char> keep(xnodes_.size(), 0);
  std::vector<int> stack{newRoot};
  while (!stack.empty()) {
    const int x = stack.back();
    stack.pop_back();
    keep[x] = 1;
    for (const int c : xnodes_[x].children) stack.push_back(c);
  }
  std::vector<char> dead(xnodes_.size(), 0);
  for (std::size_t k = 0; k < xnodes_.size(); ++k) dead[k] = xnodes_[k].alive && !keep[k] ? 1 : 0;
  const double shift = xnodes_[newRoot].cost;
  detachChild(root_, newRoot);
  XNode& nr = xnodes_[newRoot];
  nr.parent = -1;
  std::vector<State>().swap(nr.edge);
  wnodes_[nr.wnode].parent = -1;
  const int oldRoot = root_;
  root_ = newRoot;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    if (keep[k]) {
      xnodes_[k].cost -= shift;
      xnodes_[k].arrival -= shift;
    }
  }
  dead[oldRoot] = 1;
  deleteMarked(dead);
  bestGoalNode_ = -1;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    if (xnodes_[k].alive) updateArrival(static_cast<int>(k));
  }
  return root_;
}

Trajectory DtRrtPlanner::getTrajectory(int target, int from, double t0) const {
  Trajectory t;
  if (target < 0) return t;
  std::vector<int> chain;
  for (int x = target; x >= 0 && x != from; x = xnodes_[x].parent) chain.push_back(x);
  const State& s = xnodes_[from].x;
  t.points.push_back({t0, s.x, s.y, s.theta, s.v, s.omega});
  for (auto it = chain.rbegin(); it != chain.rend(); ++it)
    appendEdge(t, xnodes_[*it].edge, params_.controlCycle);
  return t;
}

TargetUpdate DtRrtPlanner::updateTargetTrajectory(const State& current) {
  TargetUpdate out;
  if (!field_) {
    out.status = PlanStatus::NoMap;
    return out;
  }
  if (!hasProblem_) {
    out.status = PlanStatus::NoProblem;
    return out;
  }
  for (double v : {current.x, current.y, current.theta, current.v, current.omega}) {
    if (!std::isfinite(v)) {
      out.status = PlanStatus::InvalidInput;
      return out;
    }
  }
  translateTree(current);
  const std::size_t before = aliveX_;
  const int target = findTrajectory();
  out.deletedNodes = before - aliveX_;
  if (target < 0 || target == root_) {
    // Nothing to branch: either the robot is already inside the goal, or no node gets closer than the root.
    out.reachesGoal = root_ >= 0 && xnodes_[root_].arrival < kInf;
    out.status = out.reachesGoal ? PlanStatus::Solved : PlanStatus::NoSolution;
    out.trajectory = getTrajectory(root_, root_, 0.0);
    return out;
  }
  out.reachesGoal = xnodes_[target].arrival < kInf;
  Trajectory committed;
  branchingTree(target, committed);  // indices stay valid: compaction waits until the end
  out.committedUntil = committed.duration();
  out.trajectory = std::move(committed);
  std::vector<int> chain;
  for (int x = target; x >= 0 && x != root_; x = xnodes_[x].parent) chain.push_back(x);
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    appendEdge(out.trajectory, xnodes_[*it].edge, params_.controlCycle);
  }
  compactIfSparse();
  out.status = out.reachesGoal ? PlanStatus::Solved : PlanStatus::Approximate;
  return out;
}

}  // namespace dtrrt::core
