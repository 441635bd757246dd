#include "dtrrt/eval/lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace dtrrt::eval {
namespace {

using core::Point2;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

double dist(Point2 a, Point2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// The planner's free cells, in grid units (cell (i, j) is the unit square [i, i+1) x [j, j+1)).
class FreeCells {
 public:
  FreeCells(const core::DistanceField& field, double radius) : grid_(field.grid()) {
    w_ = grid_.width, h_ = grid_.height;
    free_.resize(static_cast<std::size_t>(w_) * h_);
    for (int j = 0; j < h_; ++j) {
      for (int i = 0; i < w_; ++i) {
        const Point2 c = grid_.cellCenter(i, j);
        free_[static_cast<std::size_t>(j) * w_ + i] = field.clearance(c.x, c.y) > radius ? 1 : 0;
      }
    }
  }

  int width() const { return w_; }
  int height() const { return h_; }
  bool free(int i, int j) const {
    return i >= 0 && j >= 0 && i < w_ && j < h_ && free_[static_cast<std::size_t>(j) * w_ + i] != 0;
  }
  /// Coordinates within 1e-9 cells of a grid line are snapped onto it, so that world points on cell edges
  /// (0.4 / 0.1 = 4.000000000000001) keep their meaning.
  Point2 toGrid(Point2 p) const {
    return {snap((p.x - grid_.origin.x) / grid_.resolution), snap((p.y - grid_.origin.y) / grid_.resolution)};
  }
  Point2 toWorld(Point2 g) const {
    return {grid_.origin.x + g.x * grid_.resolution, grid_.origin.y + g.y * grid_.resolution};
  }
  double resolution() const { return grid_.resolution; }

  /// A grid point where the free set turns around exactly one blocked cell: the only places where a shortest
  /// path can bend (reflex vertices of the free polygon).
  bool isReflexCorner(int x, int y) const {
    const int blocked = !free(x - 1, y - 1) + !free(x, y - 1) + !free(x - 1, y) + !free(x, y);
    return blocked == 1;
  }

  /// The segment a-b (grid units) lies in the closed union of free cells, without squeezing through a point
  /// where two blocked cells touch diagonally.
  bool lineOfSight(Point2 a, Point2 b) const {
    const double dx = b.x - a.x, dy = b.y - a.y;
    if (dx == 0.0 && dy == 0.0) return pointFree(a);
    if (dx == 0.0 && isInteger(a.x))
      return alongGridLine(a.y, b.y, [&](int k) {
        return free(static_cast<int>(a.x) - 1, k) || free(static_cast<int>(a.x), k);
      });
    if (dy == 0.0 && isInteger(a.y))
      return alongGridLine(a.x, b.x, [&](int k) {
        return free(k, static_cast<int>(a.y) - 1) || free(k, static_cast<int>(a.y));
      });
    return crossingCells(a, dx, dy);
  }

 private:
  static bool isInteger(double v) { return v == std::floor(v); }
  static double snap(double v) {
    const double r = std::round(v);
    return std::abs(v - r) < kEps ? r : v;
  }

  bool pointFree(Point2 p) const {
    const int i = static_cast<int>(std::floor(p.x)), j = static_cast<int>(std::floor(p.y));
    return free(i, j) || (isInteger(p.x) && free(i - 1, j)) || (isInteger(p.y) && free(i, j - 1)) ||
           (isInteger(p.x) && isInteger(p.y) && free(i - 1, j - 1));
  }

  // Along a grid line from u0 to u1: every unit piece needs a free cell on one side.
  template <typename SideFree>
  bool alongGridLine(double u0, double u1, SideFree&& sideFree) const {
    const double lo = std::min(u0, u1), hi = std::max(u0, u1);
    for (int k = static_cast<int>(std::floor(lo)); k < hi; ++k) {
      if (std::min(hi, k + 1.0) - std::max(lo, static_cast<double>(k)) > kEps && !sideFree(k)) return false;
    }
    return true;
  }

  // Walks the pieces between successive grid-line crossings; the cell of each piece is the cell of its
  // midpoint, which is exact for segments that start or end on grid points.
  bool crossingCells(Point2 a, double dx, double dy) const {
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double tdx = dx != 0.0 ? 1.0 / std::abs(dx) : kInf, tdy = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
    double tx = dx != 0.0 ? ((sx > 0 ? std::floor(a.x) + 1 : std::ceil(a.x) - 1) - a.x) / dx : kInf;
    double ty = dy != 0.0 ? ((sy > 0 ? std::floor(a.y) + 1 : std::ceil(a.y) - 1) - a.y) / dy : kInf;
    double t = 0.0;
    int ci = 0, cj = 0;
    while (t < 1.0) {
      const double next = std::min({tx, ty, 1.0});
      if (next - t > kEps) {
        const double m = 0.5 * (t + next);
        ci = static_cast<int>(std::floor(a.x + m * dx)), cj = static_cast<int>(std::floor(a.y + m * dy));
        if (!free(ci, cj)) return false;
      }
      if (next >= 1.0) break;
      if (std::abs(tx - ty) < kEps) {  // through a grid point: one side cell must be free
        if (!free(ci + sx, cj) && !free(ci, cj + sy)) return false;
        tx += tdx, ty += tdy;
      } else if (tx < ty) {
        tx += tdx;
      } else {
        ty += tdy;
      }
      t = next;
    }
    return true;
  }

  const core::OccupancyGrid& grid_;
  int w_ = 0, h_ = 0;
  std::vector<char> free_;
};

/// A* over the visibility graph of {start} + reflex corners (+ extra targets), toward the goal disc.
class VisibilitySearch {
 public:
  VisibilitySearch(const FreeCells& cells, Point2 start, Point2 goalCentre, double goalRadius)
      : cells_(cells), centre_(goalCentre), radius_(goalRadius) {
    nodes_.push_back(start);
    for (int y = 0; y <= cells.height(); ++y) {
      for (int x = 0; x <= cells.width(); ++x) {
        if (cells.isReflexCorner(x, y)) nodes_.push_back({static_cast<double>(x), static_cast<double>(y)});
      }
    }
  }

  /// Fallback targets for a goal disc that obstacles cover in part: free cell centres inside the disc.
  void addDiscCellTargets() {
    const int i0 = static_cast<int>(std::floor(centre_.x - radius_)),
              i1 = static_cast<int>(centre_.x + radius_);
    const int j0 = static_cast<int>(std::floor(centre_.y - radius_)),
              j1 = static_cast<int>(centre_.y + radius_);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Point2 c{i + 0.5, j + 0.5};
        if (cells_.free(i, j) && dist(c, centre_) <= radius_) nodes_.push_back(c);
      }
    }
  }

  /// Length in grid units (inf when unreachable); fills the path (grid units) and the expansion count.
  double run(std::vector<Point2>& path, std::size_t& expanded) {
    const std::size_t n = nodes_.size();
    g_.assign(n, kInf);
    parent_.assign(n, -1);
    std::vector<char> closed(n, 0);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    g_[0] = 0.0;
    open.push({heuristic(0), 0});
    while (!open.empty()) {
      const auto [f, u] = open.top();
      open.pop();
      if (f >= best_) break;
      if (closed[u]) continue;
      closed[u] = 1;
      ++expanded;
      tryGoal(u);
      for (std::size_t v = 1; v < n; ++v) {
        if (closed[v]) continue;
        const double ng = g_[u] + dist(nodes_[u], nodes_[v]);
        if (ng >= g_[v] || ng + heuristic(static_cast<int>(v)) >= best_) continue;
        if (!cells_.lineOfSight(nodes_[u], nodes_[v])) continue;
        g_[v] = ng, parent_[v] = u;
        open.push({ng + heuristic(static_cast<int>(v)), static_cast<int>(v)});
      }
    }
    if (bestNode_ >= 0) path = extractPath();
    return best_;
  }

 private:
  double heuristic(int n) const { return std::max(0.0, dist(nodes_[n], centre_) - radius_); }

  void tryGoal(int u) {
    const Point2 p = nodes_[u];
    const double d = dist(p, centre_);
    if (d <= radius_) {
      if (g_[u] < best_) best_ = g_[u], bestNode_ = u, bestEnd_ = p;
      return;
    }
    const double k = (d - radius_) / d;
    const Point2 end{p.x + (centre_.x - p.x) * k, p.y + (centre_.y - p.y) * k};
    const double cost = g_[u] + d - radius_;
    if (cost < best_ && cells_.lineOfSight(p, end)) best_ = cost, bestNode_ = u, bestEnd_ = end;
  }

  std::vector<Point2> extractPath() const {
    std::vector<Point2> path;
    for (int n = bestNode_; n >= 0; n = parent_[n]) path.push_back(nodes_[n]);
    std::reverse(path.begin(), path.end());
    if (dist(path.back(), bestEnd_) > 0.0) path.push_back(bestEnd_);
    return path;
  }

  const FreeCells& cells_;
  Point2 centre_;
  double radius_;
  std::vector<Point2> nodes_;
  std::vector<double> g_;
  std::vector<int> parent_;
  double best_ = kInf;
  int bestNode_ = -1;
  Point2 bestEnd_;
};

std::string checkInputs(const core::DistanceField& field, Point2 start, const core::Goal& goal, double radius,
                        double maxV, double maxAccel) {
  if (field.empty()) return "the distance field is empty";
  for (double v : {start.x, start.y, goal.x, goal.y, goal.radius, radius, maxV, maxAccel}) {
    if (!std::isfinite(v)) return "non-finite input";
  }
  if (radius < 0.0 || goal.radius < 0.0) return "negative radius";
  if (maxV <= 0.0 || maxAccel <= 0.0) return "max velocity and acceleration must be > 0";
  return {};
}

}  // namespace

const char* toString(LowerBoundStatus status) {
  switch (status) {
    case LowerBoundStatus::Ok:
      return "ok";
    case LowerBoundStatus::StartBlocked:
      return "start blocked";
    case LowerBoundStatus::GoalUnreachable:
      return "goal unreachable";
    case LowerBoundStatus::InvalidInput:
      return "invalid input";
  }
  return "unknown";
}

double minTravelTime(double length, double maxV, double maxAccel) {
  if (!(length >= 0.0)) return kInf;
  const double accelDistance = maxV * maxV / (2.0 * maxAccel);
  if (length >= accelDistance) return length / maxV + maxV / (2.0 * maxAccel);
  return std::sqrt(2.0 * length / maxAccel);
}

bool segmentFree(const core::DistanceField& field, Point2 a, Point2 b, double robotRadius) {
  if (field.empty()) return false;
  const FreeCells cells(field, robotRadius);
  return cells.lineOfSight(cells.toGrid(a), cells.toGrid(b));
}

double pathLength(const std::vector<Point2>& path) {
  double sum = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) sum += dist(path[k - 1], path[k]);
  return sum;
}

LowerBound lowerBound(const core::DistanceField& field, Point2 start, const core::Goal& goal,
                      double robotRadius, double maxV, double maxAccel) {
  LowerBound lb;
  if (std::string err = checkInputs(field, start, goal, robotRadius, maxV, maxAccel); !err.empty()) {
    lb.message = err;
    return lb;
  }
  const FreeCells cells(field, robotRadius);
  const Point2 s = cells.toGrid(start);
  if (!cells.free(static_cast<int>(std::floor(s.x)), static_cast<int>(std::floor(s.y)))) {
    lb.status = LowerBoundStatus::StartBlocked;
    lb.message = "the robot disc at the start collides or lies outside the map";
    return lb;
  }
  const Point2 c = cells.toGrid({goal.x, goal.y});
  const double r = goal.radius / cells.resolution();
  std::vector<Point2> path;
  double length = VisibilitySearch(cells, s, c, r).run(path, lb.expanded);
  if (!std::isfinite(length)) {  // the disc may be reachable only where obstacles cut it
    VisibilitySearch fallback(cells, s, c, r);
    fallback.addDiscCellTargets();
    length = fallback.run(path, lb.expanded);
  }
  if (!std::isfinite(length)) {
    lb.status = LowerBoundStatus::GoalUnreachable;
    lb.message = "no collision-free path for the robot disc enters the goal region";
    return lb;
  }
  lb.status = LowerBoundStatus::Ok;
  lb.length = length * cells.resolution();
  lb.time = minTravelTime(lb.length, maxV, maxAccel);
  for (const Point2& p : path) lb.path.push_back(cells.toWorld(p));
  return lb;
}

}  // namespace dtrrt::eval
