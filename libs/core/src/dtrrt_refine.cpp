// Best-trajectory refinement. The first solution is a chain of short edges grown toward random samples, with
// stops and detours; ReConnectTrees removes them only slowly, because a reconnected node's children keep
// their old trajectories (paper Fig. 4). So once a solution exists, each iteration also advances a pass that
// re-solves the best trajectory's route. Waypoints are taken along it (every kRefineSpacing of arc length,
// and wherever it stops). Edges are tried from each waypoint to the next refineWindow waypoints (shortcuts,
// from the root too), both from the best trajectory's own state there and from the earliest state a new edge
// reached it with; each waypoint keeps its earliest new arrival. That is a shortest path over the waypoints
// in route order that can always fall back on the best trajectory itself, so a pass never loses. When it
// reaches the goal sooner, its chain joins the tree as new nodes, hung from a split of the best branch.
// Every edge is an ordinary one: the same controllers, the swept-disc check and the safe-stop check.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dtrrt/core/dtrrt.hpp"

namespace dtrrt::core {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// m of arc between waypoints. 0.5, 1 and 2 m were measured (anytime bench, obstacles and warehouse, 20 seeds):
// 0.5 m ended 3-8 % sooner at 100 ms than 1 m and 2 m, the same at 1 s.
constexpr double kRefineSpacing = 0.5;
}  // namespace

void DtRrtPlanner::refineStep() {
  if (params_.refineWindow <= 0 || bestGoalNode_ < 0) return;
  if (refineActive_ && refineEpoch_ != treeEpoch_) refineActive_ = false;  // the tree changed under it
  if (!refineActive_) {
    // A pass whenever the best arrival changed since the last one started (also by the last pass itself:
    // passes repeat while they gain).
    if (xnodes_[bestGoalNode_].arrival == refinedArrival_) return;
    beginRefinePass();
    return;
  }
  const std::size_t i = refineCursor_++;
  const RefinePoint& p = refinePoints_[i];
  if (p.oldUsable) refineFrom(i, p.oldState, p.oldTime, true);
  const RefineLabel& l = refineLabels_[i];
  if (l.time < kInf) refineFrom(i, l.edge.back(), l.time, false);
  if (refineCursor_ + 1 >= refinePoints_.size()) {
    refineActive_ = false;
    if (refineLabels_.back().time < xnodes_[bestGoalNode_].arrival - 1e-9) insertRefinedChain();
  }
}

// The node the new chain hangs from: the root, or a split of the best branch at the waypoint. -1 when
// growth reconnected that part of the branch during the pass (the waypoint's state is no longer there).
int DtRrtPlanner::refineBaseNode(const RefinePoint& p) {
  if (p.node < 0) return root_;
  const XNode& n = xnodes_[p.node];
  if (!n.alive || p.index >= n.edge.size()) return -1;
  const State& s = n.edge[p.index];
  if (s.x != p.oldState.x || s.y != p.oldState.y || s.theta != p.oldState.theta || s.v != p.oldState.v)
    return -1;
  return p.index + 1 == n.edge.size() ? p.node : splitStateNode(p.node, p.index);
}

void DtRrtPlanner::beginRefinePass() {
  refinedArrival_ = xnodes_[bestGoalNode_].arrival;
  std::vector<int> chain;
  for (int x = bestGoalNode_; x != root_; x = xnodes_[x].parent) chain.push_back(x);
  std::reverse(chain.begin(), chain.end());
  const State& r = xnodes_[root_].x;
  refinePoints_.assign(1, RefinePoint{{r.x, r.y}, r.theta, NodeType::Move, -1, 0, 0.0, r, true});
  const double dt = params_.controlCycle;
  double arc = 0.0;
  State prev = r;
  bool inGoal = false;
  for (const int x : chain) {
    const std::vector<State>& e = xnodes_[x].edge;
    const double t0 = xnodes_[xnodes_[x].parent].cost;
    for (std::size_t k = 0; k < e.size() && !inGoal; ++k) {
      const State& s = e[k];
      inGoal = goal_.contains(s.x, s.y);
      arc += std::hypot(s.x - prev.x, s.y - prev.y);
      prev = s;
      const bool stopped = isStopped(s);
      const Point2 last = refinePoints_.back().q;
      if (inGoal || !(arc >= kRefineSpacing || (stopped && std::hypot(s.x - last.x, s.y - last.y) > 0.1)))
        continue;
      const bool usable = k + 1 == e.size() || checker_->canStopSafely(s);
      refinePoints_.push_back({{s.x, s.y},
                               s.theta,
                               stopped ? NodeType::Stop : NodeType::Move,
                               x,
                               k,
                               t0 + static_cast<double>(k + 1) * dt,
                               s,
                               usable});
      arc = 0.0;
    }
  }
  refinePoints_.push_back({goalTarget_, 0.0, NodeType::Move, -1, 0, refinedArrival_, State{}, false});
  refineLabels_.assign(refinePoints_.size(), RefineLabel{kInf, -1, false, {}});
  refineCursor_ = 0;
  refineEpoch_ = treeEpoch_;
  refineActive_ = true;
}

void DtRrtPlanner::refineFrom(std::size_t i, const State& from, double t0, bool fromOld) {
  const double dt = params_.controlCycle;
  const std::size_t goal = refinePoints_.size() - 1;
  const std::size_t end = std::min(goal, i + static_cast<std::size_t>(params_.refineWindow));
  for (std::size_t j = i + 1; j <= end; ++j) {
    RefineLabel& lj = refineLabels_[j];
    const RefinePoint& pj = refinePoints_[j];
    const double d = std::hypot(pj.q.x - from.x, pj.q.y - from.y);
    const double toBeat = std::min(lj.time, pj.oldTime);  // no use arriving later than the best trajectory
    if (t0 + minTravelTime(from, j == goal ? d - goal_.radius : d) >= toBeat) continue;
    const double heading = j == goal ? std::atan2(pj.q.y - from.y, pj.q.x - from.x) : pj.heading;
    const NodeType other = pj.type == NodeType::Move ? NodeType::Stop : NodeType::Move;
    for (const NodeType type : {pj.type, other}) {
      ++edgesSimulated_;
      if (edges_.generate(from, pj.q, heading, type, checker_.get(), scratch_) != EdgeOutcome::Reached)
        continue;
      double t = t0 + static_cast<double>(scratch_.size()) * dt;
      if (j == goal) {
        t = kInf;
        for (std::size_t k = 0; k < scratch_.size(); ++k) {
          if (goal_.contains(scratch_[k].x, scratch_[k].y)) {
            t = t0 + static_cast<double>(k + 1) * dt;
            break;
          }
        }
      }
      if (t < lj.time) {
        lj.time = t;
        lj.pred = static_cast<int>(i);
        lj.fromOld = fromOld;
        lj.edge = scratch_;
      }
      break;
    }
  }
}

void DtRrtPlanner::insertRefinedChain() {
  std::vector<int> hops;  // waypoints reached by new edges, back to the first that starts on the old branch
  int j = static_cast<int>(refineLabels_.size()) - 1;
  while (true) {
    hops.push_back(j);
    if (refineLabels_[j].fromOld) break;
    j = refineLabels_[j].pred;
  }
  std::reverse(hops.begin(), hops.end());
  int parentX = refineBaseNode(refinePoints_[refineLabels_[hops.front()].pred]);
  if (parentX < 0) return;
  ++refinements_;
  for (const int h : hops) {
    std::vector<State>& edge = refineLabels_[h].edge;
    const State end = edge.back();
    const double cost = xnodes_[parentX].cost + static_cast<double>(edge.size()) * params_.controlCycle;
    const int w = newWorkspaceNode({end.x, end.y}, xnodes_[parentX].wnode,
                                   isStopped(end) ? NodeType::Stop : NodeType::Move);
    const int x = newStateNode(parentX, std::move(edge), cost, w);
    wnodes_[w].state = x;
    updateArrival(x);
    parentX = x;
  }
}

}  // namespace dtrrt::core
