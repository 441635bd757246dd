// DT-RRT set-up and Algorithm I (BuildTree): RandomSample, ExtendWorkspace, FindParentState, ReConnectTrees.
#include "dtrrt/core/dtrrt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dtrrt::core {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
double dist(Point2 a, Point2 b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y));
}
Point2 pos(const State& s) {
  return {s.x, s.y};
}
}  // namespace

// Least time for the robot at s to cover distance d at the limits (accelerating from s.v). Edge pruning
// compares this with the cost to beat; edges end at their closest approach, normally a few centimetres from
// the target, so the distance used is d minus that small tolerance rather than minus E_r (which would prune
// almost nothing).
double DtRrtPlanner::minTravelTime(const State& s, double d) const {
  d = std::max(0.0, d - params_.pruneTolerance);
  const double a = limits_.maxAccel, vm = limits_.maxV, v0 = std::min(s.v, vm);
  const double dAcc = (vm * vm - v0 * v0) / (2.0 * a);
  if (d <= dAcc) return (-v0 + std::sqrt(v0 * v0 + 2.0 * a * d)) / a;
  return (vm - v0) / a + (d - dAcc) / vm;
}

DtRrtPlanner::DtRrtPlanner(const RobotLimits& limits, const PlannerParams& params, std::uint64_t seed)
    : limits_(limits),
      params_(params),
      seed_(seed),
      rng_(seed),
      edges_(limits, params),
      index_(std::make_unique<WorkspaceIndex>()) {}

DtRrtPlanner::~DtRrtPlanner() = default;

Expected<void> DtRrtPlanner::setMap(const OccupancyGrid& grid, DistanceFieldOptions options) {
  if (!grid.valid()) return Error{"map is invalid (size, resolution or cell count)"};
  if (grid.origin.theta != 0.0) return Error{"maps with a rotated origin are not supported"};
  ownedField_ = std::make_shared<DistanceField>(grid, options);
  setMap(ownedField_);
  return {};
}

void DtRrtPlanner::setMap(std::shared_ptr<const DistanceField> field) {
  if (ownedField_ != field) ownedField_.reset();
  field_ = std::move(field);
  checker_ = std::make_unique<CollisionChecker>(field_.get(), limits_, params_.controlCycle);
  const OccupancyGrid& g = field_->grid();
  sampleMinX_ = g.origin.x;
  sampleMinY_ = g.origin.y;
  sampleMaxX_ = g.origin.x + g.width * g.resolution;
  sampleMaxY_ = g.origin.y + g.height * g.resolution;
  if (hasProblem_) findGoalTarget(goal_, *field_, limits_, goalTarget_);
  mapDirty_ = true;
}

Expected<void> DtRrtPlanner::applyMapPatch(int x0, int y0, int w, int h,
                                           const std::vector<std::int8_t>& data) {
  if (auto err = patchField(field_, ownedField_, x0, y0, w, h, data); !err) return err;
  setMap(field_);  // the checker, the goal target and the tree checks follow the patched field
  // Repaired at once, not at the next solve: the colliding nodes go with their descendants, the orphans are
  // reconnected and the best goal node is found again, so bestSolution() is valid on the patched map.
  prepareForPlanning();
  return {};
}

PlanStatus DtRrtPlanner::setProblem(const PlanRequest& request) {
  hasProblem_ = false;
  if (!field_) return PlanStatus::NoMap;
  std::string message;
  const PlanStatus status = checkRequest(request, *field_, limits_, message);
  if (status != PlanStatus::Accepted) return status;
  wnodes_.clear();
  xnodes_.clear();
  aliveW_ = aliveX_ = 0;
  index_->clear();
  goal_ = request.goal;
  findGoalTarget(goal_, *field_, limits_, goalTarget_);
  const State& s = request.start;
  const int w = newWorkspaceNode({s.x, s.y}, -1, isStopped(s) ? NodeType::Stop : NodeType::Move);
  root_ = newStateNode(-1, {}, 0.0, w);
  xnodes_[root_].x = s;
  wnodes_[w].state = root_;
  bestGoalNode_ = -1;
  updateArrival(root_);
  totalIterations_ = reconnections_ = edgesSimulated_ = refinements_ = 0;
  ++treeEpoch_;
  hasProblem_ = true;
  mapDirty_ = false;
  return PlanStatus::Accepted;
}

PlanResult DtRrtPlanner::solve(const StopPredicate& stop, const SolveLimits& limits) {
  if (!field_) return makeResult(PlanStatus::NoMap);
  if (!hasProblem_) return makeResult(PlanStatus::NoProblem);
  prepareForPlanning();
  std::uint64_t it = 0;
  while (it < limits.maxIterations && !(limits.stopAtFirstSolution && bestGoalNode_ >= 0) &&
         !(stop && stop())) {
    iterate();
    ++it;
  }
  PlanResult r = makeResult(PlanStatus::Solved);
  r.iterations = it;
  return r;
}

void DtRrtPlanner::iterate() {
  ++totalIterations_;
  refineStep();
  const Point2 qRand = randomSample();
  int qNear = -1;
  Point2 qNew;
  NodeType type = NodeType::Move;
  if (!extendWorkspace(qRand, qNear, qNew, type)) return;
  double cost = kInf;
  int xParent = findParentState(qNear, qNew, type, cost);
  if (xParent < 0 && type == NodeType::Move && params_.stopFallback) {
    type = NodeType::Stop;
    xParent = findParentState(qNear, qNew, type, cost);
  }
  if (xParent < 0) return;
  const int w = addNodes(qNear, qNew, type, xParent, cost);
  const int xNew = wnodes_[w].state;
  reconnectTrees(w, xNew);
  tryGoalConnection(w, xNew);
}

int DtRrtPlanner::findParentState(int qNear, Point2 qNew, NodeType type, double& bestCost) {
  int best = -1;
  bestCost = kInf;
  const double dt = params_.controlCycle;
  int tried = 0;
  const Point2 qn = wnodes_[qNear].q;
  const double heading = std::atan2(qNew.y - qn.y, qNew.x - qn.x);  // along the workspace edge
  // Bottom-up from Q_near through its workspace ancestors to the root; each offers its state node.
  // Before the first solution the tree must reach the goal, and a deep tree made every extension simulate
  // dozens of long edges from far ancestors (mostly into walls): exploration tries the nearest few only.
  const int cap = bestGoalNode_ >= 0 ? params_.maxParentCandidates : params_.exploreParentCandidates;
  for (int n = qNear; n >= 0 && tried < cap; n = wnodes_[n].parent, ++tried) {
    const int x = wnodes_[n].state;
    const XNode& xn = xnodes_[x];
    const double lowerBound = xn.cost + minTravelTime(xn.x, dist(pos(xn.x), qNew));
    if (lowerBound >= bestCost) continue;
    ++edgesSimulated_;
    if (edges_.generate(xn.x, qNew, heading, type, checker_.get(), scratch_) != EdgeOutcome::Reached)
      continue;
    const double c = xn.cost + static_cast<double>(scratch_.size()) * dt;
    if (c < bestCost) {
      bestCost = c;
      best = x;
      best_.swap(scratch_);
    }
  }
  return best;
}

int DtRrtPlanner::addNodes(int wParent, Point2 qNew, NodeType type, int xParent, double cost) {
  if (params_.snapWorkspaceToState) qNew = {best_.back().x, best_.back().y};
  const int w = newWorkspaceNode(qNew, wParent, type);
  const int x = newStateNode(xParent, std::vector<State>(best_), cost, w);
  wnodes_[w].state = x;
  updateArrival(x);
  return w;
}

void DtRrtPlanner::reconnectTrees(int qNew, int xNew) {
  if (params_.reconnectRadius <= 0.0) return;
  // The new node tries to improve its neighbours within B_r. A neighbour that improved tries its own
  // neighbours in turn (bounded by reconnectCascade), so that a better path reaches the nodes beyond it.
  cascade_.clear();
  cascade_.push_back(qNew);
  for (std::size_t head = 0; head < cascade_.size(); ++head) {
    const int q = cascade_[head];
    reconnectNeighbours(q, head == 0 ? xNew : wnodes_[q].state, true);
    if (head > 0) tryGoalConnection(q, wnodes_[q].state);  // an improved node may reach the goal sooner
  }
}

void DtRrtPlanner::reconnectNeighbours(int q, int x, bool mayCascade) {
  index_->within(wnodes_[q].q, params_.reconnectRadius, neighbours_, params_.maxReconnectNeighbours);
  // q's workspace ancestors (its parent included) are never reconnected to it: that would make a cycle.
  ++stamp_;
  wStamp_.resize(wnodes_.size(), 0);
  for (int n = q; n >= 0; n = wnodes_[n].parent) wStamp_[n] = stamp_;
  const double dt = params_.controlCycle;
  for (const std::size_t id : neighbours_) {
    const int n = static_cast<int>(id);
    if (wStamp_[n] == stamp_ || !wnodes_[n].alive) continue;
    const int s = wnodes_[n].state;
    if (s == root_) continue;
    const XNode& xn = xnodes_[x];
    const double current = xnodes_[s].cost;
    const double lowerBound = xn.cost + minTravelTime(xn.x, dist(pos(xn.x), wnodes_[n].q));
    if (lowerBound >= current) continue;
    ++edgesSimulated_;
    const Point2 qn = wnodes_[n].q;
    const double heading = std::atan2(qn.y - wnodes_[q].q.y, qn.x - wnodes_[q].q.x);
    if (edges_.generate(xn.x, qn, heading, wnodes_[n].type, checker_.get(), scratch_) !=
        EdgeOutcome::Reached) {
      continue;
    }
    const double newCost = xn.cost + static_cast<double>(scratch_.size()) * dt;
    if (newCost < current - 1e-9) {
      reconnect(n, x, newCost);
      // Cascades refine paths; before the first solution exploration matters more.
      if (mayCascade && bestGoalNode_ >= 0 && cascade_.size() <= params_.reconnectCascade)
        cascade_.push_back(n);
    }
  }
}

// Paper Fig. 4: the workspace node and its state node move under Q_new/X_new. The old state node's children
// keep their trajectories: each child's edge becomes old edge + child edge, hung from the old node's parent,
// so every edge still starts exactly at its parent's end state and no child changes cost or end state.
void DtRrtPlanner::reconnect(int n, int xNew, double newCost) {
  const int old = wnodes_[n].state;
  const int s2 = newStateNode(xNew, std::vector<State>(scratch_), newCost, n);
  wnodes_[n].state = s2;
  wnodes_[n].parent = xnodes_[xNew].wnode;
  retireStateKeepingChildren(old);
  updateArrival(s2);
  ++reconnections_;
  if (bestGoalNode_ == old) recomputeBest();
}

void DtRrtPlanner::tryGoalConnection(int qNew, int xNew) {
  const XNode& xn = xnodes_[xNew];
  if (xn.arrival < kInf) return;
  const double d = dist(pos(xn.x), goalTarget_);
  if (d > params_.goalConnectRadius) return;
  const double lowerBound = xn.cost + minTravelTime(xn.x, d - goal_.radius);
  if (bestGoalNode_ >= 0 && lowerBound >= xnodes_[bestGoalNode_].arrival) return;
  for (const NodeType type : {NodeType::Move, NodeType::Stop}) {
    ++edgesSimulated_;
    if (edges_.generate(xnodes_[xNew].x, goalTarget_, type, checker_.get(), scratch_) !=
        EdgeOutcome::Reached) {
      continue;
    }
    // Only a goal node that arrives earlier than the best one is worth keeping.
    double arrival = kInf;
    for (std::size_t k = 0; k < scratch_.size(); ++k) {
      if (goal_.contains(scratch_[k].x, scratch_[k].y)) {
        arrival = xnodes_[xNew].cost + static_cast<double>(k + 1) * params_.controlCycle;
        break;
      }
    }
    if (arrival == kInf || (bestGoalNode_ >= 0 && arrival >= xnodes_[bestGoalNode_].arrival - 1e-9)) return;
    const double cost = xnodes_[xNew].cost + static_cast<double>(scratch_.size()) * params_.controlCycle;
    best_.swap(scratch_);
    addNodes(qNew, goalTarget_, type, xNew, cost);
    return;
  }
}

void DtRrtPlanner::updateArrival(int x) {
  XNode& n = xnodes_[x];
  n.arrival = kInf;
  if (x == root_) {
    if (goal_.contains(n.x.x, n.x.y)) n.arrival = n.cost;
  } else {
    const double dt = params_.controlCycle;
    const double reach = static_cast<double>(n.edge.size()) * dt * limits_.maxV;
    if (dist(pos(n.x), {goal_.x, goal_.y}) - goal_.radius <= reach + 1e-9) {
      const double base = n.cost - static_cast<double>(n.edge.size()) * dt;
      for (std::size_t k = 0; k < n.edge.size(); ++k) {
        if (goal_.contains(n.edge[k].x, n.edge[k].y)) {
          n.arrival = base + static_cast<double>(k + 1) * dt;
          break;
        }
      }
    }
  }
  if (n.arrival < kInf && (bestGoalNode_ < 0 || n.arrival < xnodes_[bestGoalNode_].arrival))
    bestGoalNode_ = x;
}

void DtRrtPlanner::recomputeBest() {
  bestGoalNode_ = -1;
  for (std::size_t k = 0; k < xnodes_.size(); ++k) {
    const XNode& n = xnodes_[k];
    if (n.alive && n.arrival < kInf && (bestGoalNode_ < 0 || n.arrival < xnodes_[bestGoalNode_].arrival)) {
      bestGoalNode_ = static_cast<int>(k);
    }
  }
}

void DtRrtPlanner::prepareForPlanning() {
  if (mapDirty_ && hasProblem_) deleteCollidingNodes();
  mapDirty_ = false;
}

PlanResult DtRrtPlanner::makeResult(PlanStatus status) const {
  PlanResult r;
  r.seed = seed_;
  r.totalIterations = totalIterations_;
  r.workspaceNodes = aliveW_;
  r.stateNodes = aliveX_;
  if (status != PlanStatus::Solved || !hasProblem_) {
    r.status = hasProblem_ ? status : (field_ ? PlanStatus::NoProblem : PlanStatus::NoMap);
    r.message = toString(r.status);
    return r;
  }
  int target = bestGoalNode_;
  if (target >= 0) {
    r.status = PlanStatus::Solved;
    r.distanceToGoal = 0.0;
  } else {
    double bestD = kInf;
    for (std::size_t k = 0; k < xnodes_.size(); ++k) {
      if (!xnodes_[k].alive) continue;
      const double d = dist(pos(xnodes_[k].x), {goal_.x, goal_.y});
      if (d < bestD) {
        bestD = d;
        target = static_cast<int>(k);
      }
    }
    r.distanceToGoal = bestD;
    r.status = target == root_ ? PlanStatus::NoSolution : PlanStatus::Approximate;
  }
  r.trajectory = getTrajectory(target, root_, 0.0);
  if (r.status == PlanStatus::Solved) {
    truncateAtGoal(r.trajectory, goal_);
    r.travelTime = r.trajectory.duration();
  }
  return r;
}

PlanResult DtRrtPlanner::bestSolution() const {
  return makeResult(PlanStatus::Solved);
}

}  // namespace dtrrt::core
