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

/// sin(x) / x, accurate near 0.
double sinc(double x) {
  const double x2 = x * x;
  return std::abs(x) < 1e-3 ? 1.0 - x2 / 6.0 + x2 * x2 / 120.0 : std::sin(x) / x;
}

/// (sin(x) - x cos(x)) / x^3, accurate near 0 (where the difference cancels).
double sinMinusXCosOverX3(double x) {
  const double x2 = x * x;
  return std::abs(x) < 1e-2 ? 1.0 / 3.0 - x2 / 30.0 + x2 * x2 / 840.0
                            : (std::sin(x) - x * std::cos(x)) / (x2 * x);
}

/// The speed and heading bounds V(t) = min(v_max, a t) and Phi(t) of headingTravelTime, cut into pieces on
/// which the progress bound V(t) cos(beta - Phi(t)) has an elementary integral.
class HeadingProfile {
 public:
  explicit HeadingProfile(const core::RobotLimits& l)
      : vMax_(l.maxV), a_(l.maxAccel), wMax_(l.maxOmega), alpha_(l.maxAlpha) {
    const double tv = vMax_ / a_, tw = wMax_ / alpha_, t1 = std::min(tv, tw), t2 = std::max(tv, tw);
    pieces_.push_back({0.0, t1, 0.0, a_, true, 0.0, 0.0});
    if (tv < tw) {
      // Full speed while Phi is still the parabola: its chords lie above it (Phi is convex), which only
      // raises the rate bound, and make the pieces elementary. 256 chords: Phi is over-estimated by at most
      // alpha ((tw - tv) / 256)^2 / 8.
      constexpr int kChords = 256;
      for (int k = 0; k < kChords; ++k) {
        const double s0 = tv + (tw - tv) * k / kChords,
                     s1 = k + 1 == kChords ? tw : tv + (tw - tv) * (k + 1) / kChords;
        pieces_.push_back({s0, s1, vMax_, 0.0, false, phi(s0), 0.5 * alpha_ * (s0 + s1)});
      }
    } else if (tw < tv) {
      pieces_.push_back({tw, tv, a_ * tw, a_, false, phi(tw), wMax_});
    }
    pieces_.push_back({t2, kInf, vMax_, 0.0, false, phi(t2), wMax_});
  }

  double speed(double t) const { return std::min(vMax_, a_ * t); }
  double phi(double t) const {
    const double tw = wMax_ / alpha_;
    return t <= tw ? 0.5 * alpha_ * t * t : 0.5 * wMax_ * tw + wMax_ * (t - tw);
  }

  /// The least T with integral_0^T V(t) c(beta - Phi(t)) dt >= distance, c(x) = cos(x) on [0, pi/2], 1 below
  /// 0 and 0 above pi/2 (the rate bound of headingTravelTime), never above the exact value but for rounding.
  double continuousTime(double beta, double distance) const {
    if (!(distance > 0.0)) return 0.0;
    double done = 0.0;
    for (const Piece& p : pieces_) {
      // Phi grows with t, so on each piece the rate is 0, then V cos(beta - Phi), then V.
      const double tz = std::clamp(p.phiInverse(beta - 0.5 * core::kPi, alpha_), p.t0, p.t1);
      const double tf = std::clamp(p.phiInverse(beta, alpha_), tz, p.t1);
      if (tf > tz) {
        const auto turning = [&](double t) { return p.turningIntegral(beta, tz, t, alpha_); };
        const double whole = turning(tf);
        if (whole >= distance - done) return firstReaching(turning, distance - done, tz, tf);
        done += whole;
      }
      if (p.t1 > tf) {
        if (std::isinf(p.t1)) return tf + (distance - done) / p.v0;  // the last piece runs at v_max
        const auto straight = [&](double t) { return p.straightIntegral(tf, t); };
        const double whole = straight(p.t1);
        if (whole >= distance - done) return firstReaching(straight, distance - done, tf, p.t1);
        done += whole;
      }
    }
    return kInf;  // not reached: the last piece is infinite
  }

  /// The first cycle point k dt with sum_{j<k} dt (V_j + V_j+1) / 2 c(beta - (Phi_j + Phi_j+1) / 2) >=
  /// distance, if it comes before `before`; otherwise inf.
  double cycleTime(double beta, double distance, double dt, double before) const {
    if (!(distance > 0.0)) return 0.0;
    double done = 0.0;
    for (long k = 0;; ++k) {
      const double t0 = static_cast<double>(k) * dt, t1 = static_cast<double>(k + 1) * dt;
      if (!(t1 < before)) return kInf;
      const double psi = beta - 0.5 * (phi(t0) + phi(t1));
      const double c = psi <= 0.0 ? 1.0 : psi >= 0.5 * core::kPi ? 0.0 : std::cos(psi);
      done += dt * 0.5 * (speed(t0) + speed(t1)) * c;
      if (done >= distance) return t1;
    }
  }

 private:
  /// V(t) = v0 + dv (t - t0) on [t0, t1]; Phi is alpha t^2 / 2 (`parabola`, then t0 = 0 and V = a t) or
  /// phi0 + w (t - t0).
  struct Piece {
    double t0, t1, v0, dv;
    bool parabola;
    double phi0, w;

    /// When Phi reaches x (t0 if it is there already).
    double phiInverse(double x, double alpha) const {
      if (parabola) return x <= 0.0 ? t0 : std::sqrt(2.0 * x / alpha);
      return x <= phi0 ? t0 : t0 + (x - phi0) / w;
    }
    /// integral_a^b V(t) dt (V affine: the midpoint rule is exact).
    double straightIntegral(double a, double b) const { return (v0 + dv * (0.5 * (a + b) - t0)) * (b - a); }
    /// integral_a^b V(t) cos(beta - Phi(t)) dt, exactly.
    double turningIntegral(double beta, double a, double b, double alpha) const {
      if (parabola) {
        // With u = t^2: (a_max / 2) integral cos(beta - alpha u / 2) du over [a^2, b^2].
        const double du = b * b - a * a;
        return 0.5 * dv * du * sinc(0.25 * alpha * du) * std::cos(beta - 0.25 * alpha * (a * a + b * b));
      }
      // Around the midpoint m (s = t - m, h = (b - a) / 2, x = w h): the speed's constant part meets the
      // even part of cos(psi_m - w s), its slope the odd part: integral_-h^h s sin(w s) ds = 2 w h^3 f(x).
      const double h = 0.5 * (b - a), m = a + h, x = w * h;
      const double psiM = beta - (phi0 + w * (m - t0));
      const double vM = v0 + dv * (m - t0);
      return 2.0 * h * vM * sinc(x) * std::cos(psiM) +
             2.0 * dv * std::sin(psiM) * w * h * h * h * sinMinusXCosOverX3(x);
    }
  };

  /// Bisection for the least t in [lo, hi] with integral(t) >= target (integral non-decreasing,
  /// integral(hi) >= target); returns the lower end, so rounding can only make the bound smaller.
  template <typename Integral>
  static double firstReaching(const Integral& integral, double target, double lo, double hi) {
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) break;
      (integral(mid) >= target ? hi : lo) = mid;
    }
    return lo;
  }

  double vMax_, a_, wMax_, alpha_;
  std::vector<Piece> pieces_;
};

std::string checkHeadingInputs(const core::Pose2& start, const core::Goal& goal, const core::RobotLimits& l,
                               double controlCycle) {
  for (double v : {start.x, start.y, start.theta, goal.x, goal.y, goal.radius, l.radius, l.maxV, l.maxOmega,
                   l.maxAccel, l.maxAlpha, controlCycle}) {
    if (!std::isfinite(v)) return "non-finite input";
  }
  if (l.radius < 0.0 || goal.radius < 0.0) return "negative radius";
  if (l.maxV <= 0.0 || l.maxAccel <= 0.0 || l.maxOmega <= 0.0 || l.maxAlpha <= 0.0)
    return "velocity, turn rate and acceleration limits must be > 0";
  if (controlCycle < 0.0) return "negative control cycle";
  return {};
}

/// T_u of headingTravelTime for one direction (the smaller of the continuous and cycle bounds).
double directionTime(const HeadingProfile& profile, double beta, double distance, double controlCycle) {
  const double t = profile.continuousTime(beta, distance);
  return controlCycle > 0.0 ? std::min(t, profile.cycleTime(beta, distance, controlCycle, t)) : t;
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
  lb.pathTime = lb.time = minTravelTime(lb.length, maxV, maxAccel);
  for (const Point2& p : path) lb.path.push_back(cells.toWorld(p));
  return lb;
}

double headingProgressTime(double beta, double distance, const core::RobotLimits& limits,
                           double controlCycle) {
  if (!std::isfinite(beta) || std::isnan(distance) ||
      !checkHeadingInputs({}, {}, limits, controlCycle).empty())
    return std::numeric_limits<double>::quiet_NaN();
  return directionTime(HeadingProfile(limits), std::clamp(beta, 0.0, core::kPi), distance, controlCycle);
}

double headingTravelTime(const core::Pose2& start, const core::Goal& goal, const core::RobotLimits& limits,
                         double controlCycle) {
  if (!checkHeadingInputs(start, goal, limits, controlCycle).empty())
    return std::numeric_limits<double>::quiet_NaN();
  const double dx = goal.x - start.x, dy = goal.y - start.y;
  if (std::hypot(dx, dy) <= goal.radius) return 0.0;
  const HeadingProfile profile(limits);
  const auto timeAlong = [&](double angle) {
    const double beta = std::abs(core::wrapAngle(angle - start.theta));
    return directionTime(profile, beta, dx * std::cos(angle) + dy * std::sin(angle) - goal.radius,
                         controlCycle);
  };
  // Every direction gives a valid bound, so the largest found is one; more directions only tighten it.
  constexpr int kDirections = 180;
  double bestAngle = std::atan2(dy, dx), best = timeAlong(bestAngle);
  for (int k = 0; k < kDirections; ++k) {
    const double angle = 2.0 * core::kPi * k / kDirections;
    if (const double t = timeAlong(angle); t > best) best = t, bestAngle = angle;
  }
  // Local refinement: step to the better neighbour, halving the step when neither is better (capped: the
  // bound only needs to be a bound, the last digits are a matter of taste).
  double step = core::kPi / kDirections;
  for (int k = 0; k < 200 && step > 1e-7; ++k) {
    const double left = timeAlong(bestAngle - step), right = timeAlong(bestAngle + step);
    if (left > best && left >= right) {
      best = left, bestAngle -= step;
    } else if (right > best) {
      best = right, bestAngle += step;
    } else {
      step *= 0.5;
    }
  }
  return best;
}

LowerBound lowerBound(const core::DistanceField& field, const core::Pose2& start, const core::Goal& goal,
                      const core::RobotLimits& limits, double controlCycle) {
  if (std::string err = checkHeadingInputs(start, goal, limits, controlCycle); !err.empty()) {
    LowerBound lb;
    lb.message = err;
    return lb;
  }
  LowerBound lb = lowerBound(field, {start.x, start.y}, goal, limits.radius, limits.maxV, limits.maxAccel);
  if (lb.status == LowerBoundStatus::InvalidInput) return lb;
  lb.headingTime = headingTravelTime(start, goal, limits, controlCycle);
  if (lb.status == LowerBoundStatus::Ok) lb.time = std::max(lb.pathTime, lb.headingTime);
  return lb;
}

}  // namespace dtrrt::eval
