// The conventional kinodynamic RRT baseline (one state tree, state-space metric, same edges and controllers).
#include "dtrrt/core/rrt.hpp"

#include <cmath>
#include <limits>
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop

namespace dtrrt::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Node i as a point of R^4: (x, y, w cos(theta), w sin(theta)).
struct Cloud {
  const std::vector<RrtPlanner::Node>* nodes;
  std::size_t kdtree_get_point_count() const { return nodes->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    const State& s = (*nodes)[i].x;
    switch (dim) {
      case 0:
        return s.x;
      case 1:
        return s.y;
      case 2:
        return RrtPlanner::kHeadingWeight * std::cos(s.theta);
      default:
        return RrtPlanner::kHeadingWeight * std::sin(s.theta);
    }
  }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bb*/) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 4,
                                                        std::uint32_t>;

double arrivalOf(const RrtPlanner::Node& n, const Goal& goal, double dt) {
  const double base = n.cost - static_cast<double>(n.edge.size()) * dt;
  for (std::size_t k = 0; k < n.edge.size(); ++k) {
    if (goal.contains(n.edge[k].x, n.edge[k].y)) return base + static_cast<double>(k + 1) * dt;
  }
  return kInf;
}

}  // namespace

struct RrtPlanner::Index {
  Cloud cloud;
  Tree tree;
  explicit Index(const std::vector<Node>* nodes)
      : cloud{nodes}, tree(4, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16), 1U << 24) {}
};

RrtPlanner::RrtPlanner(const RobotLimits& limits, const PlannerParams& params, std::uint64_t seed)
    : limits_(limits), params_(params), seed_(seed), rng_(seed), edges_(limits, params) {}

RrtPlanner::~RrtPlanner() = default;

Expected<void> RrtPlanner::setMap(const OccupancyGrid& grid, DistanceFieldOptions options) {
  if (!grid.valid()) return Error{"map is invalid (size, resolution or cell count)"};
  if (grid.origin.theta != 0.0) return Error{"maps with a rotated origin are not supported"};
  ownedField_ = std::make_shared<DistanceField>(grid, options);
  setMap(ownedField_);
  return {};
}

void RrtPlanner::setMap(std::shared_ptr<const DistanceField> field) {
  if (ownedField_ != field) ownedField_.reset();
  field_ = std::move(field);
  checker_ = std::make_unique<CollisionChecker>(field_.get(), limits_, params_.controlCycle);
  hasProblem_ = false;  // the baseline does not repair its tree: a new map needs a new problem
}

Expected<void> RrtPlanner::applyMapPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) {
  if (auto err = patchField(field_, ownedField_, x0, y0, w, h, data); !err) return err;
  setMap(field_);  // the checker, the goal target and the tree checks follow the patched field
  return {};
}

PlanStatus RrtPlanner::setProblem(const PlanRequest& request) {
  hasProblem_ = false;
  if (!field_) return PlanStatus::NoMap;
  std::string message;
  const PlanStatus status = checkRequest(request, *field_, limits_, message);
  if (status != PlanStatus::Accepted) return status;
  goal_ = request.goal;
  nodes_.clear();
  index_.reset();
  index_ = std::make_unique<Index>(&nodes_);
  Node root;
  root.x = request.start;
  nodes_.push_back(root);
  index_->tree.addPoints(0, 0);
  bestGoalNode_ = goal_.contains(root.x.x, root.x.y) ? 0 : -1;
  nearestToGoal_ = 0;
  totalIterations_ = 0;
  hasProblem_ = true;
  return PlanStatus::Accepted;
}

PlanResult RrtPlanner::solve(const StopPredicate& stop, const SolveLimits& limits) {
  if (!field_) return makeResult(PlanStatus::NoMap);
  if (!hasProblem_) return makeResult(PlanStatus::NoProblem);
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

void RrtPlanner::iterate() {
  ++totalIterations_;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const OccupancyGrid& g = field_->grid();
  Point2 target{goal_.x, goal_.y};
  if (u01(rng_) >= params_.goalBias) {
    target = {g.origin.x + u01(rng_) * g.width * g.resolution,
              g.origin.y + u01(rng_) * g.height * g.resolution};
  }
  const double heading = 2.0 * kPi * u01(rng_);
  const double q[4] = {target.x, target.y, kHeadingWeight * std::cos(heading),
                       kHeadingWeight * std::sin(heading)};
  std::uint32_t idx = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, std::uint32_t> result(1);
  result.init(&idx, &d2);
  index_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  if (result.size() == 0) return;
  const State from = nodes_[idx].x;
  const double d = std::hypot(target.x - from.x, target.y - from.y);
  if (d < 1e-3) return;
  const double len = std::min(d, params_.stepLength);
  const Point2 qNew{from.x + (target.x - from.x) * len / d, from.y + (target.y - from.y) * len / d};
  const NodeType type = u01(rng_) < params_.stopNodeProbability ? NodeType::Stop : NodeType::Move;
  if (edges_.generate(from, qNew, type, checker_.get(), scratch_) != EdgeOutcome::Reached) return;
  addNode(static_cast<int>(idx), type);
}

void RrtPlanner::addNode(int parent, NodeType /*type*/) {
  Node n;
  n.parent = parent;
  n.edge = scratch_;
  n.x = n.edge.back();
  n.cost = nodes_[parent].cost + static_cast<double>(n.edge.size()) * params_.controlCycle;
  nodes_.push_back(std::move(n));
  const auto id = static_cast<std::uint32_t>(nodes_.size() - 1);
  index_->tree.addPoints(id, id);
  const Node& added = nodes_.back();
  const double arrival = arrivalOf(added, goal_, params_.controlCycle);
  if (arrival < kInf) {
    const double best =
        bestGoalNode_ >= 0 ? arrivalOf(nodes_[bestGoalNode_], goal_, params_.controlCycle) : kInf;
    if (arrival < best) bestGoalNode_ = static_cast<int>(id);
  }
  const State& nr = nodes_[nearestToGoal_].x;
  if (std::hypot(added.x.x - goal_.x, added.x.y - goal_.y) < std::hypot(nr.x - goal_.x, nr.y - goal_.y)) {
    nearestToGoal_ = static_cast<int>(id);
  }
}

PlanResult RrtPlanner::makeResult(PlanStatus status) const {
  PlanResult r;
  r.seed = seed_;
  r.totalIterations = totalIterations_;
  r.stateNodes = nodes_.size();
  if (status != PlanStatus::Solved || !hasProblem_) {
    r.status = hasProblem_ ? status : (field_ ? PlanStatus::NoProblem : PlanStatus::NoMap);
    r.message = toString(r.status);
    return r;
  }
  const int target = bestGoalNode_ >= 0 ? bestGoalNode_ : nearestToGoal_;
  std::vector<int> chain;
  for (int x = target; x > 0; x = nodes_[x].parent) chain.push_back(x);
  const State& s = nodes_[0].x;
  r.trajectory.points.push_back({0.0, s.x, s.y, s.theta, s.v, s.omega});
  for (auto it = chain.rbegin(); it != chain.rend(); ++it)
    appendEdge(r.trajectory, nodes_[*it].edge, params_.controlCycle);
  if (bestGoalNode_ >= 0) {
    r.status = PlanStatus::Solved;
    truncateAtGoal(r.trajectory, goal_);
    r.travelTime = r.trajectory.duration();
    r.distanceToGoal = 0.0;
  } else {
    r.status = target == 0 ? PlanStatus::NoSolution : PlanStatus::Approximate;
    r.distanceToGoal = std::hypot(nodes_[target].x.x - goal_.x, nodes_[target].x.y - goal_.y);
  }
  return r;
}

PlanResult RrtPlanner::bestSolution() const {
  return makeResult(PlanStatus::Solved);
}

TreeView RrtPlanner::treeView() const {
  TreeView v;
  for (const Node& n : nodes_) v.states.push_back({n.x, n.parent, n.cost, -1, n.edge});
  v.root = nodes_.empty() ? -1 : 0;
  return v;
}

}  // namespace dtrrt::core
