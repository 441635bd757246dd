#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dtrrt::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double pathLength(const std::vector<core::Point2>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    len += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  return len;
}

core::Point2 pointAlong(const std::vector<core::Point2>& path, double s) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double seg = std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    if (s <= seg && seg > 0.0) {
      const double f = s / seg;
      return {path[i - 1].x + f * (path[i].x - path[i - 1].x),
              path[i - 1].y + f * (path[i].y - path[i - 1].y)};
    }
    s -= seg;
  }
  return path.back();
}

}  // namespace

core::Point2 Shape::centreAt(double t) const {
  if (path.empty()) return {};
  const double len = pathLength(path);
  if (path.size() == 1 || len <= 0.0 || speed <= 0.0) return path.front();
  // Back and forth: the period is two lengths.
  double s = std::fmod(std::max(0.0, t) * speed, 2.0 * len);
  if (s > len) s = 2.0 * len - s;
  return pointAlong(path, s);
}

double Shape::distance(core::Point2 p, double t) const {
  const core::Point2 c = centreAt(t);
  const double dx = p.x - c.x;
  const double dy = p.y - c.y;
  if (kind == Kind::Circle) return std::hypot(dx, dy) - radius;
  const double qx = std::abs(dx) - halfX;
  const double qy = std::abs(dy) - halfY;
  const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  return outside + std::min(std::max(qx, qy), 0.0);
}

double Shape::rayHit(core::Point2 o, core::Point2 d, double t) const {
  const core::Point2 c = centreAt(t);
  const double ox = o.x - c.x;
  const double oy = o.y - c.y;
  if (kind == Kind::Circle) {
    const double b = ox * d.x + oy * d.y;
    const double cc = ox * ox + oy * oy - radius * radius;
    const double disc = b * b - cc;
    if (disc < 0.0) return kInf;
    const double s = -b - std::sqrt(disc);
    if (s >= 0.0) return s;
    return cc <= 0.0 ? 0.0 : kInf;  // inside the circle: hit at once
  }
  // Slab test against the box.
  double tmin = -kInf, tmax = kInf;
  const double o2[2] = {ox, oy}, d2[2] = {d.x, d.y}, h[2] = {halfX, halfY};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d2[k]) < 1e-12) {
      if (std::abs(o2[k]) > h[k]) return kInf;
      continue;
    }
    double t1 = (-h[k] - o2[k]) / d2[k];
    double t2 = (h[k] - o2[k]) / d2[k];
    if (t1 > t2) std::swap(t1, t2);
    tmin = std::max(tmin, t1);
    tmax = std::min(tmax, t2);
  }
  if (tmax < std::max(tmin, 0.0)) return kInf;
  return std::max(tmin, 0.0);
}

double World::gridClearance(core::Point2 p) const {
  const double conservative = field_->clearance(p.x, p.y);
  const core::OccupancyGrid& g = field_->grid();
  int ci = 0, cj = 0;
  g.worldToCell(p.x, p.y, ci, cj);
  if (!g.inBounds(ci, cj)) return 0.0;
  // The conservative field is at most two half-diagonals short of the truth: beyond a metre that is close
  // enough.
  if (conservative > 1.0) return conservative;
  const double reach = conservative + 2.0 * g.resolution * std::sqrt(2.0) + g.resolution;
  const int n = static_cast<int>(std::ceil(reach / g.resolution));
  double best = reach;
  for (int j = cj - n; j <= cj + n; ++j) {
    for (int i = ci - n; i <= ci + n; ++i) {
      if (g.inBounds(i, j) && !field_->isObstacle(i, j)) continue;
      const double x0 = g.origin.x + i * g.resolution;
      const double y0 = g.origin.y + j * g.resolution;
      const double dx = std::max({x0 - p.x, 0.0, p.x - (x0 + g.resolution)});
      const double dy = std::max({y0 - p.y, 0.0, p.y - (y0 + g.resolution)});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

double World::clearance(core::Point2 p, double t) const {
  double c = gridClearance(p);
  for (const Shape& s : shapes_) c = std::min(c, s.distance(p, t));
  for (const Shape& s : others_) c = std::min(c, s.distance(p, t));
  return c;
}

double World::gridRay(core::Point2 o, core::Point2 d, double maxRange) const {
  // Sphere tracing on the conservative clearance, then cell-exact steps once close to an obstacle.
  const core::OccupancyGrid& g = field_->grid();
  const double fine = 0.25 * g.resolution;
  double s = 0.0;
  while (s < maxRange) {
    const double x = o.x + s * d.x;
    const double y = o.y + s * d.y;
    int i = 0, j = 0;
    g.worldToCell(x, y, i, j);
    if (!g.inBounds(i, j) || field_->isObstacle(i, j)) return s;
    const double c = field_->clearance(x, y);
    s += std::max(c, fine);
  }
  return maxRange;
}

double World::rayCast(core::Point2 o, double angle, double maxRange, double t) const {
  const core::Point2 d{std::cos(angle), std::sin(angle)};
  double range = gridRay(o, d, maxRange);
  for (const Shape& s : shapes_) range = std::min(range, s.rayHit(o, d, t));
  for (const Shape& s : others_) range = std::min(range, s.rayHit(o, d, t));
  return std::min(range, maxRange);
}

}  // namespace dtrrt::sim
