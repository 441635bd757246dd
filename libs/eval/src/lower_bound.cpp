#include "dtrrt/eval/lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace dtrrt::eval {
namespace {

using core::Point2;
constexpr double kInf = std::numeric_limits<double>::infinity();

double dist(Point2 a, Point2 b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

/// The free-cell test and grid geometry shared by line of sight and the search.
class FreeCells {
 public:
  FreeCells(const core::DistanceField& field, double radius)
      : field_(field), grid_(field.grid()), r_(radius) {}

  int width() const { return grid_.width; }
  int height() const { return grid_.height; }
  bool free(int i, int j) const {
    if (!grid_.inBounds(i, j)) return false;
    const Point2 c = grid_.cellCenter(i, j);
    return field_.clearance(c.x, c.y) > r_;
  }
  Point2 centre(int i, int j) const { return grid_.cellCenter(i, j); }
  double fx(double x) const { return (x - grid_.origin.x) / grid_.resolution; }
  double fy(double y) const { return (y - grid_.origin.y) / grid_.resolution; }

  /// Amanatides-Woo traversal of every cell the segment crosses.
  bool lineOfSight(Point2 a, Point2 b) const {
    const double x0 = fx(a.x), y0 = fy(a.y), x1 = fx(b.x), y1 = fy(b.y);
    int i = static_cast<int>(std::floor(x0)), j = static_cast<int>(std::floor(y0));
    const int iEnd = static_cast<int>(std::floor(x1)), jEnd = static_cast<int>(std::floor(y1));
    if (!free(i, j) || !free(iEnd, jEnd)) return false;
    const double dx = x1 - x0, dy = y1 - y0;
    const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
    const double tdx = dx != 0.0 ? 1.0 / std::abs(dx) : kInf;
    const double tdy = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
    double tx = dx != 0.0 ? ((sx > 0 ? i + 1 : i) - x0) / dx : kInf;
    double ty = dy != 0.0 ? ((sy > 0 ? j + 1 : j) - y0) / dy : kInf;
    constexpr double kCornerEps = 1e-9;
    for (int guard = std::abs(iEnd - i) + std::abs(jEnd - j) + 2; guard > 0 && (i != iEnd || j != jEnd);
         --guard) {
      if (std::min(tx, ty) > 1.0) break;  // rounding: the end cell is already reached
      if (std::abs(tx - ty) < kCornerEps) {
        if (!free(i + sx, j) || !free(i, j + sy)) return false;  // squeezing through a corner point
        i += sx, j += sy, tx += tdx, ty += tdy;
      } else if (tx < ty) {
        i += sx, tx += tdx;
      } else {
        j += sy, ty += tdy;
      }
      if (!free(i, j)) return false;
    }
    return true;
  }

 private:
  const core::DistanceField& field_;
  const core::OccupancyGrid& grid_;
  double r_;
};

/// Lazy Theta* toward a goal disc (see the header for the exact definition).
class DiscSearch {
 public:
  DiscSearch(const FreeCells& cells, Point2 start, const core::Goal& goal)
      : cells_(cells), start_(start), goal_(goal) {
    const std::size_t n = static_cast<std::size_t>(cells.width()) * cells.height();
    g_.assign(n, kInf);
    parent_.assign(n, -1);
    closed_.assign(n, 0);
  }

  LowerBound run(int si, int sj) {
    startId_ = id(si, sj);
    g_[startId_] = 0.0;
    parent_[startId_] = startId_;
    open_.push({heuristic(startId_), startId_});
    LowerBound lb;
    while (!open_.empty()) {
      const auto [f, u] = open_.top();
      open_.pop();
      if (f >= best_) break;
      if (closed_[u]) continue;
      closed_[u] = 1;
      ++lb.expanded;
      repairParent(u);
      tryGoal(u);
      expand(u);
    }
    if (bestNode_ < 0) {
      lb.status = LowerBoundStatus::GoalUnreachable;
      lb.message = "no collision-free path for the robot disc enters the goal region";
      return lb;
    }
    lb.status = LowerBoundStatus::Ok;
    lb.length = best_;
    lb.path = extractPath();
    return lb;
  }

 private:
  struct Entry {
    double f;
    int id;
    bool operator>(const Entry& o) const { return f > o.f; }
  };

  int id(int i, int j) const { return j * cells_.width() + i; }
  int ci(int n) const { return n % cells_.width(); }
  int cj(int n) const { return n / cells_.width(); }
  Point2 pos(int n) const { return n == startId_ ? start_ : cells_.centre(ci(n), cj(n)); }
  double heuristic(int n) const { return std::max(0.0, dist(pos(n), {goal_.x, goal_.y}) - goal_.radius); }

  // Lazy Theta*: the parent was assumed visible when u was generated; if it is not, take the best closed
  // neighbour (an 8-connected step is always free: diagonals never cut corners).
  void repairParent(int u) {
    if (u == startId_ || cells_.lineOfSight(pos(parent_[u]), pos(u))) return;
    g_[u] = kInf;
    forEachNeighbour(u, [&](int n) {
      if (!closed_[n]) return;
      const double g = g_[n] + dist(pos(n), pos(u));
      if (g < g_[u]) g_[u] = g, parent_[u] = n;
    });
  }

  void tryGoal(int u) {
    const Point2 p = pos(u), c{goal_.x, goal_.y};
    const double d = dist(p, c);
    if (d <= goal_.radius) {
      if (g_[u] < best_) best_ = g_[u], bestNode_ = u, bestEnd_ = p;
      return;
    }
    const double k = (d - goal_.radius) / d;
    const Point2 end{p.x + (c.x - p.x) * k, p.y + (c.y - p.y) * k};
    const double cost = g_[u] + d - goal_.radius;
    if (cost < best_ && cells_.lineOfSight(p, end)) best_ = cost, bestNode_ = u, bestEnd_ = end;
  }

  void expand(int u) {
    const int pu = parent_[u];
    forEachNeighbour(u, [&](int n) {
      if (closed_[n]) return;
      const double g = g_[pu] + dist(pos(pu), pos(n));
      if (g < g_[n]) {
        g_[n] = g;
        parent_[n] = pu;
        open_.push({g + heuristic(n), n});
      }
    });
  }

  template <typename F>
  void forEachNeighbour(int u, F&& f) const {
    const int i = ci(u), j = cj(u);
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || !cells_.free(i + di, j + dj)) continue;
        if (di != 0 && dj != 0 && (!cells_.free(i + di, j) || !cells_.free(i, j + dj))) continue;
        f(id(i + di, j + dj));
      }
    }
  }

  std::vector<Point2> extractPath() const {
    std::vector<Point2> path;
    for (int n = bestNode_;; n = parent_[n]) {
      path.push_back(pos(n));
      if (n == startId_) break;
    }
    std::reverse(path.begin(), path.end());
    if (dist(path.back(), bestEnd_) > 0.0) path.push_back(bestEnd_);
    return path;
  }

  const FreeCells& cells_;
  Point2 start_;
  core::Goal goal_;
  int startId_ = -1;
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<char> closed_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open_;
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
  return FreeCells(field, robotRadius).lineOfSight(a, b);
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
  int si = 0, sj = 0;
  field.grid().worldToCell(start.x, start.y, si, sj);
  if (!cells.free(si, sj)) {
    lb.status = LowerBoundStatus::StartBlocked;
    lb.message = "the robot disc at the start collides or lies outside the map";
    return lb;
  }
  lb = DiscSearch(cells, start, goal).run(si, sj);
  if (lb.status == LowerBoundStatus::Ok) lb.time = minTravelTime(lb.length, maxV, maxAccel);
  return lb;
}

}  // namespace dtrrt::eval
