// How the executive brings the robot to rest: on a braking tail checked against the map, in the goal region
// where it can, and how it moves a robot clear that came to rest too close to an obstacle.
#include <algorithm>
#include <cmath>

#include "executive.hpp"

namespace dtrrt::planner {
namespace {

bool atRestExactly(const core::State& s) {
  return s.v == 0.0 && s.omega == 0.0;
}

/// Index of the first point at or after time t (the last point if none).
std::size_t firstFrom(const core::Trajectory& traj, double t) {
  for (std::size_t k = 0; k < traj.points.size(); ++k) {
    if (traj.points[k].t >= t - 1e-9) return k;
  }
  return traj.points.empty() ? 0 : traj.points.size() - 1;
}

}  // namespace

core::Trajectory Executive::brakingTail(const core::TrajectoryPoint& p) const {
  core::Trajectory tail;
  core::State s = core::toState(p);
  const double dt = params_.controlCycle;
  for (int k = 0; k < 10000 && !atRestExactly(s); ++k) {
    s = core::stepDynamics(s, {0.0, 0.0}, limits_, dt);
    tail.points.push_back({p.t + (k + 1) * dt, s.x, s.y, s.theta, s.v, s.omega});
  }
  return tail;
}

std::optional<core::Trajectory> Executive::brakingFrom(const core::TrajectoryPoint& p) const {
  core::Trajectory tail = brakingTail(p);
  std::vector<core::State> states;
  states.reserve(tail.points.size());
  for (const auto& q : tail.points) states.push_back(core::toState(q));
  if (!states.empty() && !planner_->checker()->sweptFree(core::toState(p), states.data(), states.size())) {
    return std::nullopt;
  }
  return tail;
}

void Executive::settle(double now, const std::string& reason) {
  status_.reason = reason;
  if (plan_.empty() || atRestExactly(core::toState(plan_.points.back()))) return;
  // Brake at the earliest point from which braking is free; the end of the commitment always is (its
  // state passed the safe-stop test), so it is the last resort.
  const std::size_t first = firstFrom(plan_, now + exec_.start_delay_s);
  const std::size_t root = std::max(first, firstFrom(plan_, rootTime_));
  std::size_t at = root;
  std::optional<core::Trajectory> tail;
  for (std::size_t k = first; k <= root && k < plan_.points.size(); ++k) {
    tail = brakingFrom(plan_.points[k]);
    if (tail) {
      at = k;
      break;
    }
  }
  plan_.points.resize(std::min(at + 1, plan_.points.size()));
  if (!tail) tail = brakingTail(plan_.points.back());
  plan_.points.insert(plan_.points.end(), tail->points.begin(), tail->points.end());
  rootTime_ = plan_.points.back().t;
  rootState_ = core::toState(plan_.points.back());
}

bool Executive::finishInGoal(double now) {
  const double from = now + exec_.start_delay_s;
  std::size_t firstIn = plan_.points.size();
  for (std::size_t k = firstFrom(plan_, from); k < plan_.points.size(); ++k) {
    if (goal_.contains(plan_.points[k].x, plan_.points[k].y)) {
      firstIn = k;
      break;
    }
  }
  if (firstIn == plan_.points.size()) return false;
  // The earliest point from which braking at the planning limits ends at rest inside the goal region.
  for (std::size_t k = firstFrom(plan_, from); k < plan_.points.size(); ++k) {
    const auto& p = plan_.points[k];
    if (k > firstIn && !goal_.contains(p.x, p.y)) break;
    // Not yet: the robot keeps to the plan until the braking has to start (two cycles of slack).
    if (p.t > from + 2.0 * params_.controlCycle) return false;
    auto tail = brakingFrom(p);
    const core::TrajectoryPoint& rest = tail && !tail->points.empty() ? tail->points.back() : p;
    if (!tail || !goal_.contains(rest.x, rest.y)) continue;
    plan_.points.resize(k + 1);
    plan_.points.insert(plan_.points.end(), tail->points.begin(), tail->points.end());
    rootTime_ = plan_.points.back().t;
    rootState_ = core::toState(plan_.points.back());
    phase_ = Phase::Arrived;
    status_.code = ExecutiveStatus::Code::GoalReached;
    status_.reason = "braking to rest in the goal region";
    return true;
  }
  return false;
}

bool Executive::restOfPlanIsFree(double now) const {
  std::vector<core::State> states;
  for (const auto& p : plan_.points) {
    if (p.t >= now - 0.1) states.push_back(core::toState(p));
  }
  if (states.size() < 2) return true;
  return planner_->checker()->sweptFree(states.front(), states.data() + 1, states.size() - 1);
}

bool Executive::escapeFromObstacle(double now, const core::State& start) {
  const core::DistanceField& field = planner_->checker()->field();
  const double radius = limits_.radius;
  const double c0 = field.clearance(start.x, start.y) - radius;
  if (c0 < -exec_.escape_depth) return false;
  // Away from the nearest obstacle: the direction in which the clearance grows most, 0.1 m out.
  double bestHeading = start.theta;
  double best = -1e9;
  for (int k = 0; k < 32; ++k) {
    const double a = 2.0 * core::kPi * k / 32.0;
    const double c = field.clearance(start.x + 0.1 * std::cos(a), start.y + 0.1 * std::sin(a));
    if (c > best) {
      best = c;
      bestHeading = a;
    }
  }
  const double dt = params_.controlCycle;
  core::Trajectory escape;
  double t = now + exec_.start_delay_s;
  core::State s = start;
  escape.points.push_back({t, s.x, s.y, s.theta, 0.0, 0.0});
  auto push = [&](core::Velocity desired) {
    s = core::stepDynamics(s, desired, limits_, dt);
    t += dt;
    escape.points.push_back({t, s.x, s.y, s.theta, s.v, s.omega});
  };
  // A disc turning on the spot sweeps nothing new: the turn is always safe.
  for (int k = 0; k < 400; ++k) {
    const double err = core::wrapAngle(bestHeading - s.theta);
    if (std::abs(err) < 0.03 && std::abs(s.omega) < 1e-3) break;
    push({0.0, std::clamp(1.5 * err, -limits_.maxOmega, limits_.maxOmega)});
  }
  while (!atRestExactly(s) && std::abs(s.omega) > 0.0) push({0.0, 0.0});
  // Then straight out, slowly, as long as every step gains clearance.
  double last = field.clearance(s.x, s.y);
  for (int k = 0; k < 200 && field.clearance(s.x, s.y) - radius < 0.05; ++k) {
    push({exec_.escape_speed, 0.0});
    const double c = field.clearance(s.x, s.y);
    if (c < last - 1e-3) return false;
    last = c;
  }
  for (int k = 0; k < 1000 && !atRestExactly(s); ++k) {
    push({0.0, 0.0});
    if (field.clearance(s.x, s.y) - radius < c0 - 1e-3) return false;
  }
  if (field.clearance(s.x, s.y) - radius <= 0.0) return false;
  plan_ = escape;
  rootTime_ = t;
  rootState_ = s;
  phase_ = Phase::WaitingForRest;
  status_.code = ExecutiveStatus::Code::Planning;
  status_.reason = "the start is too close to an obstacle: moving clear first";
  return true;
}

void Executive::turnOnTheSpot(double now, const core::State& start) {
  const double dt = params_.controlCycle;
  core::Trajectory turn;
  double t = now + exec_.start_delay_s;
  core::State s = start;
  turn.points.push_back({t, s.x, s.y, s.theta, 0.0, 0.0});
  // A full circle at the turn-rate limit, then braking: the turn sweeps nothing the disc does not cover.
  double turned = 0.0;
  for (int k = 0; k < 2000 && !(turned >= 2.0 * core::kPi - 0.3 && atRestExactly(s)); ++k) {
    const double previous = s.theta;
    const bool brakeNow = turned + s.omega * s.omega / (2.0 * limits_.maxAlpha) >= 2.0 * core::kPi;
    s = core::stepDynamics(s, {0.0, brakeNow ? 0.0 : limits_.maxOmega}, limits_, dt);
    turned += std::abs(core::wrapAngle(s.theta - previous));
    t += dt;
    turn.points.push_back({t, s.x, s.y, s.theta, s.v, s.omega});
  }
  plan_ = turn;
  rootTime_ = t;
  rootState_ = s;
  escaping_ = false;
  phase_ = Phase::WaitingForRest;
}

}  // namespace dtrrt::planner
