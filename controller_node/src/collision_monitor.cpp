#include "collision_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace dtrrt::controller {

std::vector<core::State> CollisionMonitor::stopZone(const core::State& robot,
                                                    const std::vector<core::State>& intended) const {
  std::vector<core::State> poses{robot};
  if (!intended.empty()) {
    const double v = std::abs(robot.v);
    // At least the margin ahead along the trajectory: at rest or creeping the stopping distance is nil,
    // and a robot stopped by an obstacle whose trajectory still leads into it crept into it, clear, start,
    // stop, closer each time by what the motor's lag let through (seen in deploy.netns.monitor_*).
    const double stopping =
        std::max(params_.margin, v * params_.reactionTime + v * v / (2.0 * params_.limits.maxAccel));
    double length = 0.0;
    core::State last = robot;
    for (const core::State& s : intended) {
      if (length >= stopping) break;
      length += std::hypot(s.x - last.x, s.y - last.y);
      poses.push_back(s);
      last = s;
    }
    return poses;
  }
  core::State s = robot;
  const double dt = params_.step;
  for (double t = 0.0; t < params_.reactionTime; t += dt) {
    s = core::integrate(s, {s.v, s.omega}, dt);
    poses.push_back(s);
  }
  // Braking at the limits ends in finitely many steps; the cap only guards against bad limits.
  for (int k = 0; k < 10000 && (s.v != 0.0 || s.omega != 0.0); ++k) {
    s = core::stepDynamics(s, {0.0, 0.0}, params_.limits, dt);
    poses.push_back(s);
  }
  return poses;
}

namespace {

/// Whether p is in the way of the robot at pose s: inside its disc, or within the margin straight ahead of
/// its middle half. The margin is not applied sideways, so that the walls and door jambs the planner passes
/// with less clearance than the margin do not stop the robot.
bool inTheWay(const core::State& s, core::Point2 p, double radius, double margin) {
  const double dx = p.x - s.x, dy = p.y - s.y;
  const double ahead = dx * std::cos(s.theta) + dy * std::sin(s.theta);
  const double side = -dx * std::sin(s.theta) + dy * std::cos(s.theta);
  if (dx * dx + dy * dy < radius * radius) return true;
  return ahead > 0.0 && std::abs(side) < 0.5 * radius &&
         ahead < std::sqrt(radius * radius - side * side) + margin;
}

}  // namespace

Intrusion CollisionMonitor::check(const core::State& robot, const std::vector<core::Point2>& points,
                                  const std::vector<core::State>& intended) const {
  const std::vector<core::State> zone = stopZone(robot, intended);
  const double radius = params_.limits.radius;
  const double reach = radius + params_.margin;
  double length = 0.0;
  for (std::size_t k = 1; k < zone.size(); ++k) {
    length += std::hypot(zone[k].x - zone[k - 1].x, zone[k].y - zone[k - 1].y);
  }
  Intrusion out;
  out.zoneLength = length;
  double nearest = 1e300;
  for (const core::Point2& p : points) {
    const double d0 = std::hypot(p.x - robot.x, p.y - robot.y);
    if (d0 > length + reach || d0 >= nearest) continue;
    double closest = d0;
    bool inWay = false;
    for (const core::State& s : zone) {
      closest = std::min(closest, std::hypot(p.x - s.x, p.y - s.y));
      inWay = inWay || inTheWay(s, p, radius, params_.margin);
    }
    // Only what the motion brings closer: at rest, or driving away, nothing can be run into.
    if (inWay && closest < d0 - 1e-9) {
      out.intruded = true;
      nearest = d0;
      out.distance = d0;
    }
  }
  return out;
}

Intrusion CollisionMonitor::checkMovers(const core::State& robot, const std::vector<Mover>& movers,
                                        const std::vector<core::State>& intended) const {
  Intrusion out;
  if (movers.empty()) return out;
  const double v = std::abs(robot.v);
  // At least 1.5 s: a robot that starts again after a stop is slow, and its own stopping time would let it
  // creep into a robot it is about to meet.
  const double window = std::max(1.5, params_.reactionTime + v / params_.limits.maxAccel + 0.5);
  // Own poses every `step` seconds: the trajectory ahead, or braking where there is none.
  // The first pose is the robot itself: `intended` starts at now, where the reference may lead or trail it.
  std::vector<core::State> own = intended.empty() ? stopZone(robot) : intended;
  own.front() = robot;
  const auto steps = static_cast<std::size_t>(std::ceil(window / params_.step));
  double nearest = 1e300;
  for (const Mover& m : movers) {
    const double reach = params_.limits.radius + m.radius + params_.margin;
    const double d0 = std::hypot(m.state.x - robot.x, m.state.y - robot.y);
    // Farther than both can travel in the window: cannot meet.
    if (d0 - reach > window * (params_.limits.maxV + std::abs(m.state.v)) || d0 >= nearest) continue;
    core::State other = m.state;
    for (std::size_t k = 0; k <= steps; ++k) {
      const core::State& self = own[std::min(k, own.size() - 1)];
      const double d = std::hypot(other.x - self.x, other.y - self.y);
      if (d < reach && d < d0 - 1e-9) {
        out.intruded = true;
        out.distance = d0;
        nearest = d0;
        break;
      }
      other = core::integrate(other, {other.v, other.omega}, params_.step);
    }
  }
  if (out.intruded) out.zoneLength = v * window;
  return out;
}

std::vector<core::Point2> scanPoints(const core::State& pose, double angleMin, double angleIncrement,
                                     const std::vector<float>& ranges, double rangeMin, double rangeMax) {
  std::vector<core::Point2> out;
  out.reserve(ranges.size());
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    const double r = ranges[k];
    if (!std::isfinite(r) || r < rangeMin || r >= rangeMax) continue;
    const double a = pose.theta + angleMin + static_cast<double>(k) * angleIncrement;
    out.push_back({pose.x + r * std::cos(a), pose.y + r * std::sin(a)});
  }
  return out;
}

}  // namespace dtrrt::controller
