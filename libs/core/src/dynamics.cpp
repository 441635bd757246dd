#include "dtrrt/core/dynamics.hpp"

#include <algorithm>
#include <cmath>

namespace dtrrt::core {

Velocity limitVelocity(const State& current, Velocity desired, const RobotLimits& limits, double dt) {
  const double dvMax = limits.maxAccel * dt;
  const double dwMax = limits.maxAlpha * dt;
  const double v = current.v + std::clamp(desired.v - current.v, -dvMax, dvMax);
  const double w = current.omega + std::clamp(desired.omega - current.omega, -dwMax, dwMax);
  return {std::clamp(v, 0.0, limits.maxV), std::clamp(w, -limits.maxOmega, limits.maxOmega)};
}

State integrate(const State& s, Velocity next, double dt) {
  const double v = 0.5 * (s.v + next.v);
  const double w = 0.5 * (s.omega + next.omega);
  const double half = 0.5 * w * dt;
  // Exact arc: chord length v dt sin(h)/h along the mean heading theta + h (h = half the turn).
  const double h2 = half * half;
  const double sinc = std::abs(half) < 1e-2 ? 1.0 - h2 / 6.0 + h2 * h2 / 120.0 : std::sin(half) / half;
  const double chord = v * dt * sinc;
  const double th = s.theta + half;
  State out = s;
  out.x += chord * std::cos(th);
  out.y += chord * std::sin(th);
  out.theta = wrapAngle(s.theta + 2.0 * half);
  out.v = next.v;
  out.omega = next.omega;
  return out;
}

State stepDynamics(const State& s, Velocity desired, const RobotLimits& limits, double dt) {
  return integrate(s, limitVelocity(s, desired, limits, dt), dt);
}

Velocity aicardi(const State& s, Point2 target, double approachHeading, const ControllerGains& g) {
  // Robot pose in the target frame (origin at the target, x axis along the approach heading).
  const double c = std::cos(approachHeading), sn = std::sin(approachHeading);
  const double dx = s.x - target.x, dy = s.y - target.y;
  const double px = c * dx + sn * dy;
  const double py = -sn * dx + c * dy;
  const double th = wrapAngle(s.theta - approachHeading);
  const double rho = std::sqrt(px * px + py * py);
  if (rho < 1e-6) return {0.0, 0.0};
  const double gamma = wrapAngle(std::atan2(py, px) - th + kPi);
  const double delta = wrapAngle(gamma + th);
  const double v = g.k1 * rho * std::cos(gamma);
  if (std::abs(gamma) < 1e-3) return {v, 0.0};  // the paper's fix of the rho = 0 singularity
  const double factor = g.aicardiFactor == AicardiFactor::SinCosOverGamma
                            ? std::sin(gamma) * std::cos(gamma) / gamma
                            : std::sin(gamma) / gamma;
  return {v, g.k2 * gamma + g.k1 * factor * (gamma + g.k3 * delta)};
}

KanayamaReference KanayamaReference::at(const Pose2& p, double v, std::optional<double> omega) {
  return {p, std::cos(p.theta), std::sin(p.theta), v, omega};
}

Velocity kanayamaLaw(const State& s, const KanayamaReference& ref, const ControllerGains& g) {
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  const double dx = ref.pose.x - s.x, dy = ref.pose.y - s.y;
  const double xe = c * dx + sn * dy;
  const double ye = -sn * dx + c * dy;
  const double cte = ref.cosTheta * c + ref.sinTheta * sn;  // cos(theta_r - theta)
  const double ste = ref.sinTheta * c - ref.cosTheta * sn;  // sin(theta_r - theta)
  const double te = wrapAngle(ref.pose.theta - s.theta);
  return {ref.v * cte + g.kx * xe, ref.omega.value_or(te) + ref.v * (g.ky * ye + g.ktheta * ste)};
}

Velocity kanayama(const State& s, const Pose2& ref, double vMax, const ControllerGains& g) {
  return kanayamaLaw(s, KanayamaReference::at(ref, vMax), g);
}

Velocity trackReference(const State& s, const TrajectoryPoint& ref, const ControllerGains& g) {
  return kanayamaLaw(s, KanayamaReference::at({ref.x, ref.y, ref.theta}, ref.v, ref.omega), g);
}

int brakingCycles(const State& s, const RobotLimits& limits, double dt) {
  const double nv = std::ceil(s.v / (limits.maxAccel * dt) - 1e-9);
  const double nw = std::ceil(std::abs(s.omega) / (limits.maxAlpha * dt) - 1e-9);
  return static_cast<int>(std::max({0.0, nv, nw}));
}

}  // namespace dtrrt::core
