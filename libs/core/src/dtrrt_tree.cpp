// DT-RRT tree bookkeeping: node creation, deletion with orphan reconnection (paper Fig. 5), compaction,
// views.
#include <algorithm>
#include <cmath>

#include "dtrrt/core/dtrrt.hpp"

namespace dtrrt::core {

int DtRrtPlanner::newStateNode(int parent, std::vector<State>&& edge, double cost, int wnode) {
  XNode n;
  if (!edge.empty()) n.x = edge.back();
  n.parent = parent;
  n.wnode = wnode;
  n.cost = cost;
  n.edge = std::move(edge);
  xnodes_.push_back(std::move(n));
  const int id = static_cast<int>(xnodes_.size()) - 1;
  if (parent >= 0) xnodes_[parent].children.push_back(id);
  ++aliveX_;
  return id;
}

int DtRrtPlanner::newWorkspaceNode(Point2 q, int parent, NodeType type) {
  WNode n;
  n.q = q;
  n.parent = parent;
  n.type = type;
  wnodes_.push_back(n);
  index_->add(q);  // ids of the index follow wnodes_ indices
  ++aliveW_;
  return static_cast<int>(wnodes_.size()) - 1;
}

void DtRrtPlanner::detachChild(int parent, int child) {
  auto& c = xnodes_[parent].children;
  c.erase(std::remove(c.begin(), c.end(), child), c.end());
}

void DtRrtPlanner::retireStateKeepingChildren(int x) {
  const int p = xnodes_[x].parent;
  const std::vector<int> children = std::move(xnodes_[x].children);
  for (const int c : children) {
    XNode& cn = xnodes_[c];
    cn.edge.insert(cn.edge.begin(), xnodes_[x].edge.begin(), xnodes_[x].edge.end());
    cn.parent = p;
    xnodes_[p].children.push_back(c);
    updateArrival(c);
  }
  detachChild(p, x);
  XNode& o = xnodes_[x];
  o.alive = false;
  o.children.clear();
  std::vector<State>().swap(o.edge);
  --aliveX_;
}

std::size_t DtRrtPlanner::deleteCollidingNodes() {
  if (!hasProblem_ || !checker_) return 0;
  std::vector<char> dead(xnodes_.size(), 0);
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    const XNode& n = xnodes_[k];
    if (!n.alive || static_cast<int>(k) == root_) continue;
    const State& from = xnodes_[n.parent].x;
    if (!checker_->sweptFree(from, n.edge.data(), n.edge.size()) || !checker_->canStopSafely(n.x))
      dead[k] = 1;
  }
  mapDirty_ = false;
  const std::size_t count = deleteMarked(dead);
  if (count > 0 && bestGoalNode_ < 0) reconnectGoal();
  compactIfSparse();
  return count;
}

// Deletes the marked state nodes and all their descendants, their workspace nodes, and reconnects the
// workspace nodes left without a parent.
std::size_t DtRrtPlanner::deleteMarked(std::vector<char>& dead) {
  dead.resize(xnodes_.size(), 0);
  std::vector<int> stack;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    if (dead[k] && xnodes_[k].alive) stack.push_back(static_cast<int>(k));
  }
  while (!stack.empty()) {
    const int x = stack.back();
    stack.pop_back();
    for (const int c : xnodes_[x].children) {
      if (!dead[c]) {
        dead[c] = 1;
        stack.push_back(c);
      }
    }
  }
  std::size_t count = 0;
  std::vector<char> wDead(wnodes_.size(), 0);
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    XNode& n = xnodes_[k];
    if (!dead[k] || !n.alive) continue;
    if (n.parent >= 0 && !dead[n.parent]) detachChild(n.parent, static_cast<int>(k));
    n.alive = false;
    n.children.clear();
    std::vector<State>().swap(n.edge);
    --aliveX_;
    ++count;
    if (n.wnode >= 0 && wnodes_[n.wnode].alive) {
      wnodes_[n.wnode].alive = false;
      wDead[n.wnode] = 1;
      index_->remove(static_cast<std::size_t>(n.wnode));
      --aliveW_;
    }
  }
  if (count == 0) return 0;
  ++treeEpoch_;
  std::vector<int> orphans;
  for (std::size_t k = 0; k < wnodes_.size(); ++k) {
    const WNode& w = wnodes_[k];
    if (w.alive && w.parent >= 0 && wDead[w.parent]) orphans.push_back(static_cast<int>(k));
  }
  reconnectOrphans(orphans);
  if (bestGoalNode_ >= 0 && !xnodes_[bestGoalNode_].alive) recomputeBest();
  return count;
}

// The deletion took every goal node (only a goal node that beats the best is ever kept, so they all hang
// from one branch, the one the obstacle fell on): the surviving nodes nearest the goal try an edge to it,
// cheapest first, before growth has to find the goal again.
void DtRrtPlanner::reconnectGoal() {
  index_->within(goalTarget_, params_.goalConnectRadius, neighbours_, 64);
  std::vector<std::pair<double, int>> candidates;
  for (const std::size_t id : neighbours_) {
    const WNode& w = wnodes_[id];
    if (!w.alive || w.state < 0 || !xnodes_[w.state].alive) continue;
    const XNode& x = xnodes_[w.state];
    const double d = std::hypot(x.x.x - goalTarget_.x, x.x.y - goalTarget_.y);
    candidates.emplace_back(x.cost + minTravelTime(x.x, d - goal_.radius), static_cast<int>(id));
  }
  std::sort(candidates.begin(), candidates.end());
  if (candidates.size() > 16) candidates.resize(16);
  for (const auto& [bound, w] : candidates) {
    if (bestGoalNode_ >= 0 && bound >= xnodes_[bestGoalNode_].arrival) break;
    tryGoalConnection(w, wnodes_[w].state);
  }
}

bool DtRrtPlanner::isWorkspaceAncestor(int maybeAncestor, int node) const {
  for (int n = node; n >= 0; n = wnodes_[n].parent) {
    if (n == maybeAncestor) return true;
  }
  return false;
}

// Paper Fig. 5: an orphaned workspace node takes as parent the workspace node of its state node's parent
// (walking further up the state tree if that would close a cycle).
void DtRrtPlanner::reconnectOrphans(const std::vector<int>& orphans) {
  for (const int w : orphans) wnodes_[w].parent = -1;
  for (const int w : orphans) {
    if (wnodes_[w].state == root_) continue;
    for (int p = xnodes_[wnodes_[w].state].parent; p >= 0; p = xnodes_[p].parent) {
      const int candidate = xnodes_[p].wnode;
      if (!isWorkspaceAncestor(w, candidate)) {
        wnodes_[w].parent = candidate;
        break;
      }
    }
  }
}

void DtRrtPlanner::compactIfSparse() {
  if (xnodes_.size() > 256 && aliveX_ * 2 < xnodes_.size()) compact();
}

void DtRrtPlanner::compact() {
  ++treeEpoch_;
  std::vector<int> xMap(xnodes_.size(), -1), wMap(wnodes_.size(), -1);
  int nx = 0, nw = 0;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    if (xnodes_[k].alive) xMap[k] = nx++;
  }
  for (std::size_t k = 0; k < wnodes_.size(); ++k) {
    if (wnodes_[k].alive) wMap[k] = nw++;
  }
  std::vector<XNode> xs;
  xs.reserve(nx);
  for (auto& n : xnodes_) {
    if (!n.alive) continue;
    n.parent = n.parent >= 0 ? xMap[n.parent] : -1;
    n.wnode = wMap[n.wnode];
    for (int& c : n.children) c = xMap[c];
    xs.push_back(std::move(n));
  }
  std::vector<WNode> ws;
  ws.reserve(nw);
  index_->clear();
  for (auto& w : wnodes_) {
    if (!w.alive) continue;
    w.parent = w.parent >= 0 ? wMap[w.parent] : -1;
    w.state = xMap[w.state];
    ws.push_back(w);
    index_->add(w.q);
  }
  xnodes_ = std::move(xs);
  wnodes_ = std::move(ws);
  root_ = xMap[root_];
  bestGoalNode_ = bestGoalNode_ >= 0 ? xMap[bestGoalNode_] : -1;
  wStamp_.assign(wnodes_.size(), 0);
  stamp_ = 0;
}

TreeView DtRrtPlanner::treeView() const {
  TreeView v;
  std::vector<int> xMap(xnodes_.size(), -1), wMap(wnodes_.size(), -1);
  for (std::size_t k = 0, n = 0; k < xnodes_.size(); ++k) {
    if (xnodes_[k].alive) xMap[k] = static_cast<int>(n++);
  }
  for (std::size_t k = 0, n = 0; k < wnodes_.size(); ++k) {
    if (wnodes_[k].alive) wMap[k] = static_cast<int>(n++);
  }
  for (const auto& w : wnodes_) {
    if (!w.alive) continue;
    v.workspace.push_back({w.q, w.parent >= 0 ? wMap[w.parent] : -1, w.type, xMap[w.state]});
  }
  for (const auto& x : xnodes_) {
    if (!x.alive) continue;
    v.states.push_back({x.x, x.parent >= 0 ? xMap[x.parent] : -1, x.cost, wMap[x.wnode], x.edge});
  }
  v.root = root_ >= 0 ? xMap[root_] : -1;
  return v;
}

}  // namespace dtrrt::core
