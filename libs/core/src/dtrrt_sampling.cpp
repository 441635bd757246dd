// DT-RRT RandomSample and ExtendWorkspace (Algorithm I, lines 4 and 5).
#include <algorithm>
#include <cmath>

#include "dtrrt/core/dtrrt.hpp"

namespace dtrrt::core {
namespace {
double dist(Point2 a, Point2 b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y));
}
Point2 pos(const State& s) {
  return {s.x, s.y};
}
}  // namespace

Point2 DtRrtPlanner::randomSample() {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double u = u01(rng_);
  const bool solved = bestGoalNode_ >= 0;
  if (!solved && u < params_.goalBias) return goalTarget_;
  if (solved && u < params_.goalBias + params_.goalFocusBias) {
    // Informed sample: the ellipse of points whose detour could still beat the best arrival time.
    const Point2 a = pos(xnodes_[root_].x);
    const double cMin = dist(a, goalTarget_);
    const double cBest = xnodes_[bestGoalNode_].arrival * limits_.maxV + goal_.radius;
    if (cBest > cMin + 1e-6) {
      const double r = std::sqrt(u01(rng_));
      const double phi = 2.0 * kPi * u01(rng_);
      const double ex = 0.5 * cBest * r * std::cos(phi);
      const double ey = 0.5 * std::sqrt(cBest * cBest - cMin * cMin) * r * std::sin(phi);
      const double th = std::atan2(goalTarget_.y - a.y, goalTarget_.x - a.x);
      return {0.5 * (a.x + goalTarget_.x) + std::cos(th) * ex - std::sin(th) * ey,
              0.5 * (a.y + goalTarget_.y) + std::sin(th) * ex + std::cos(th) * ey};
    }
  }
  if (solved && u > 1.0 - params_.bridgeBias - params_.pathBias) {
    // Near the best trajectory: local refinement of the current solution.
    const XNode* n = &xnodes_[bestGoalNode_];
    std::vector<int>& chain = cascade_;  // reuse a buffer: not in use outside reconnectTrees
    chain.clear();
    for (int x = bestGoalNode_; x >= 0; x = xnodes_[x].parent) chain.push_back(x);
    n = &xnodes_[chain[std::uniform_int_distribution<std::size_t>(0, chain.size() - 1)(rng_)]];
    const State& s = n->edge.empty()
                         ? n->x
                         : n->edge[std::uniform_int_distribution<std::size_t>(0, n->edge.size() - 1)(rng_)];
    std::normal_distribution<double> gauss(0.0, params_.pathSigma);
    return {s.x + gauss(rng_), s.y + gauss(rng_)};
  }
  if (u > 1.0 - params_.bridgeBias) {
    Point2 m;
    if (bridgeSample(m)) return m;
  }
  Point2 p;
  for (int tries = 0; tries < 20; ++tries) {
    p = {sampleMinX_ + u01(rng_) * (sampleMaxX_ - sampleMinX_),
         sampleMinY_ + u01(rng_) * (sampleMaxY_ - sampleMinY_)};
    if (field_->discFree(p.x, p.y, limits_.radius)) break;
  }
  return p;
}

// Bridge test (Hsu et al.): two nearby blocked points whose midpoint is free mark a narrow passage.
bool DtRrtPlanner::bridgeSample(Point2& m) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, params_.bridgeSigma);
  for (int tries = 0; tries < 10; ++tries) {
    const Point2 a{sampleMinX_ + u01(rng_) * (sampleMaxX_ - sampleMinX_),
                   sampleMinY_ + u01(rng_) * (sampleMaxY_ - sampleMinY_)};
    if (field_->discFree(a.x, a.y, limits_.radius)) continue;
    const Point2 b{a.x + gauss(rng_), a.y + gauss(rng_)};
    if (field_->discFree(b.x, b.y, limits_.radius)) continue;
    m = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    if (field_->discFree(m.x, m.y, limits_.radius)) return true;
  }
  return false;
}

bool DtRrtPlanner::extendWorkspace(Point2 qRand, int& qNear, Point2& qNew, NodeType& type) {
  std::size_t id = 0;
  if (!index_->nearest(qRand, id)) return false;
  qNear = static_cast<int>(id);
  const Point2 a = wnodes_[qNear].q;
  const double d = dist(a, qRand);
  if (d < 1e-3) return false;
  const double ux = (qRand.x - a.x) / d, uy = (qRand.y - a.y) / d;
  const double len = std::min(params_.stepLength, d);
  // Walk the segment with distance-field strides; keep the free part (minus a margin) if long enough.
  double t = 0.0;
  double freeLen = len;
  while (t < len) {
    const double c = field_->clearance(a.x + ux * t, a.y + uy * t) - limits_.radius;
    if (c < 0.01) {
      if (!params_.extendToObstacle) return false;
      freeLen = t - 0.05;
      break;
    }
    t += c;
  }
  if (freeLen < std::min(len, 0.5 * params_.extendRadius)) return false;
  qNew = {a.x + ux * freeLen, a.y + uy * freeLen};
  const bool tight = field_->clearance(qNew.x, qNew.y) - limits_.radius < params_.tightClearance;
  const double pStop = std::min(1.0, params_.stopNodeProbability * (tight ? 2.5 : 1.0));
  type = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < pStop ? NodeType::Stop : NodeType::Move;
  return true;
}

}  // namespace dtrrt::core
