#include "dtrrt/core/edge.hpp"

#include <algorithm>
#include <cmath>

namespace dtrrt::core {
namespace {

constexpr double kFaceTolerance = 0.03;  // rad: a stop start turns on the spot until this close
constexpr double kStopTolerance = 0.02;  // m: Aicardi hands over to braking this close to the target
constexpr double kBrakeSlack = 0.9;      // stop edges plan their braking at 90 % of a_max

double distanceTo(const State& s, Point2 p) {
  const double dx = s.x - p.x, dy = s.y - p.y;
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

EdgeType edgeType(const State& from, NodeType endType) {
  if (isStopped(from)) return endType == NodeType::Stop ? EdgeType::StopStop : EdgeType::StopMove;
  return endType == NodeType::Stop ? EdgeType::MoveStop : EdgeType::MoveMove;
}

bool CollisionChecker::begin(Sweep& sweep, const State& s) const {
  const double c = field_->clearance(s.x, s.y) - limits_.radius;
  sweep = {0.0, c, 0.0};
  return c > 0.0;
}

bool CollisionChecker::advance(Sweep& sweep, const State& prev, const State& s) const {
  sweep.lastArc = sweep.arc;
  sweep.arc += 0.5 * (prev.v + s.v) * dt_;  // arc length >= chord: balls measured in arc length are safe
  if (sweep.arc < sweep.clearedTo) return true;
  const double c = field_->clearance(s.x, s.y) - limits_.radius;
  if (c <= 0.0) return false;
  double reach = sweep.clearedTo;
  if (c < sweep.arc - reach) {
    // The previous state was skipped; its own ball may close the gap.
    const double cp = field_->clearance(prev.x, prev.y) - limits_.radius;
    reach = std::max(reach, sweep.lastArc + cp);
    if (c < sweep.arc - reach) return false;
  }
  sweep.clearedTo = std::max(reach, sweep.arc + c);
  return true;
}

bool CollisionChecker::sweptFree(const State& from, const State* states, std::size_t n) const {
  Sweep sweep;
  if (!begin(sweep, from)) return false;
  const State* prev = &from;
  for (std::size_t k = 0; k < n; ++k) {
    if (!advance(sweep, *prev, states[k])) return false;
    prev = &states[k];
  }
  return true;
}

bool CollisionChecker::canStopSafely(const State& s) const {
  const double c = field_->clearance(s.x, s.y) - limits_.radius;
  if (c <= 0.0) return false;
  const double brakingDistance = s.v * s.v / (2.0 * limits_.maxAccel) + s.v * dt_;
  if (c > brakingDistance) return true;
  Sweep sweep;
  begin(sweep, s);
  State cur = s;
  const int n = brakingCycles(s, limits_, dt_);
  for (int k = 0; k < n; ++k) {
    const State next = stepDynamics(cur, {0.0, 0.0}, limits_, dt_);
    if (!advance(sweep, cur, next)) return false;
    cur = next;
  }
  return true;
}

bool EdgeGenerator::push(State& s, Velocity desired, const CollisionChecker* checker,
                         CollisionChecker::Sweep& sweep, std::vector<State>& out) const {
  const double dt = params_.controlCycle;
  const State next = integrate(s, limitVelocity(s, desired, limits_, dt), dt);
  if (checker != nullptr && !checker->advance(sweep, s, next)) return false;
  out.push_back(next);
  s = next;
  return static_cast<double>(out.size()) * dt <= params_.maxEdgeDuration;
}

bool EdgeGenerator::turnOnSpot(State& s, double heading, const CollisionChecker* checker,
                               CollisionChecker::Sweep& sweep, std::vector<State>& out) const {
  const double dwStep = limits_.maxAlpha * params_.controlCycle;
  while (true) {
    const double e = wrapAngle(heading - s.theta);
    if (std::abs(e) < kFaceTolerance && std::abs(s.omega) <= dwStep) {
      if (s.omega == 0.0) return true;
      if (!push(s, {0.0, 0.0}, checker, sweep, out)) return false;
      continue;
    }
    // Fastest rotation that can still stop at the heading: omega^2 = 2 alpha |e|.
    const double w =
        std::copysign(std::min(limits_.maxOmega, std::sqrt(2.0 * limits_.maxAlpha * std::abs(e))), e);
    if (!push(s, {0.0, w}, checker, sweep, out)) return false;
  }
}

bool EdgeGenerator::runController(State& s, Point2 target, NodeType endType, double heading,
                                  const CollisionChecker* checker, CollisionChecker::Sweep& sweep,
                                  std::vector<State>& out) const {
  const ControllerGains& g = params_.gains;
  const KanayamaReference ref = KanayamaReference::at({target.x, target.y, heading}, limits_.maxV);
  double dPrev = distanceTo(s, target);
  while (true) {
    Velocity u;
    if (endType == NodeType::Stop) {
      if (dPrev < kStopTolerance) return true;
      u = aicardi(s, target, heading, g);
      // Saturation by the dynamic constraint: never faster than what can still brake before the target.
      u.v = std::min(u.v, std::sqrt(2.0 * kBrakeSlack * limits_.maxAccel * dPrev));
    } else {
      u = kanayamaLaw(s, ref, g);
    }
    const State before = s;
    const std::size_t sizeBefore = out.size();
    if (!push(s, u, checker, sweep, out)) return false;
    const double d = distanceTo(s, target);
    if (d > dPrev || (d == dPrev && isStopped(s))) {
      // Distance stopped decreasing: a move edge ends at its closest approach, a stop edge brakes from here.
      if (endType == NodeType::Move && out.size() > 1) {
        out.resize(sizeBefore);
        s = before;
      }
      return true;
    }
    dPrev = d;
  }
}

bool EdgeGenerator::brake(State& s, const CollisionChecker* checker, CollisionChecker::Sweep& sweep,
                          std::vector<State>& out) const {
  while (!isStopped(s)) {
    if (!push(s, {0.0, 0.0}, checker, sweep, out)) return false;
  }
  return true;
}

void EdgeGenerator::appendBraking(const State& s, std::vector<State>& out) const {
  State cur = s;
  while (!isStopped(cur)) {
    cur = stepDynamics(cur, {0.0, 0.0}, limits_, params_.controlCycle);
    out.push_back(cur);
  }
}

EdgeOutcome EdgeGenerator::generate(const State& from, Point2 target, NodeType endType,
                                    const CollisionChecker* checker, std::vector<State>& out) const {
  return generate(from, target, std::atan2(target.y - from.y, target.x - from.x), endType, checker, out);
}

EdgeOutcome EdgeGenerator::generate(const State& from, Point2 target, double approachHeading,
                                    NodeType endType, const CollisionChecker* checker,
                                    std::vector<State>& out) const {
  // A stop start turns on the spot to face the target. It first tries stopping the turn turnInPlaceAbove
  // short (the controller finishes it while already moving, which is faster), then, if that fails, the full
  // turn (straight out of a stop: what threads narrow passages).
  const double facing = std::atan2(target.y - from.y, target.x - from.x);
  const double e0 = wrapAngle(facing - from.theta);
  if (isStopped(from) && std::abs(e0) >= params_.turnInPlaceAbove) {
    const double partial = wrapAngle(facing - std::copysign(0.8 * params_.turnInPlaceAbove, e0));
    const EdgeOutcome first = simulate(from, target, endType, partial, approachHeading, checker, out);
    if (first == EdgeOutcome::Reached) return first;
    return simulate(from, target, endType, facing, approachHeading, checker, out);
  }
  return simulate(from, target, endType, isStopped(from) ? facing : from.theta, approachHeading, checker,
                  out);
}

EdgeOutcome EdgeGenerator::simulate(const State& from, Point2 target, NodeType endType, double faceHeading,
                                    double approachHeading, const CollisionChecker* checker,
                                    std::vector<State>& out) const {
  out.clear();
  CollisionChecker::Sweep sweep;
  if (checker != nullptr && !checker->begin(sweep, from)) return EdgeOutcome::Collision;
  State s = from;
  if (isStopped(from) && std::abs(wrapAngle(faceHeading - from.theta)) >= kFaceTolerance &&
      !turnOnSpot(s, faceHeading, checker, sweep, out)) {
    return EdgeOutcome::Collision;
  }
  if (!runController(s, target, endType, approachHeading, checker, sweep, out)) return EdgeOutcome::Collision;
  if (endType == NodeType::Stop && !brake(s, checker, sweep, out)) return EdgeOutcome::Collision;
  if (out.empty() || distanceTo(s, target) > params_.extendRadius) return EdgeOutcome::Missed;
  if (checker != nullptr && endType == NodeType::Move && !checker->canStopSafely(s))
    return EdgeOutcome::Unsafe;
  return EdgeOutcome::Reached;
}

}  // namespace dtrrt::core
