#include "base_model.hpp"

#include <algorithm>
#include <cmath>

#include "dtrrt/core/frames.hpp"

namespace dtrrt::sim {

BaseModel::BaseModel(BaseParams params, const core::State& start)
    : params_(params), start_(start), truth_(start), rng_(params.seed) {
  start_.v = start_.omega = truth_.v = truth_.omega = 0.0;
}

Expected<void> BaseModel::command(const core::Velocity& cmd, double now, double stamp) {
  if (!std::isfinite(cmd.v) || !std::isfinite(cmd.omega) || !std::isfinite(stamp)) {
    ++refused_;
    return Error{"cmd_vel holds a NaN or infinite value"};
  }
  const double heard = stamp > 0.0 ? stamp : now;
  if (now - heard >= params_.cmdTimeout) {
    ++refused_;
    return Error{"cmd_vel stamped " + std::to_string(now - heard) +
                 " s before its arrival (cmd_vel_timeout " + std::to_string(params_.cmdTimeout) +
                 " s): is the sender's clock behind the base's?"};
  }
  ++commands_;
  pending_.push_back({now + (params_.ideal ? 0.0 : params_.delay), heard, cmd});
  return {};
}

core::Velocity BaseModel::limit(const core::Velocity& target, double dt) const {
  const core::RobotLimits& l = params_.limits;
  const double dv = std::clamp(target.v - setpoint_.v, -l.maxAccel * dt, l.maxAccel * dt);
  const double dw = std::clamp(target.omega - setpoint_.omega, -l.maxAlpha * dt, l.maxAlpha * dt);
  return {std::clamp(setpoint_.v + dv, -l.maxV, l.maxV),
          std::clamp(setpoint_.omega + dw, -l.maxOmega, l.maxOmega)};
}

void BaseModel::step(double now, double dt) {
  while (!pending_.empty() && pending_.front().effectiveAt <= now + 1e-9) {
    target_ = pending_.front().cmd;
    lastHeard_ = pending_.front().heardAt;
    pending_.pop_front();
  }
  const bool quiet = now - lastHeard_ > params_.cmdTimeout;
  if (quiet && !timedOut_) {
    timedOut_ = true;
    ++timeouts_;
    notice = "cmd_vel timed out (no command for " + std::to_string(params_.cmdTimeout) + " s): braking";
  } else if (!quiet && timedOut_) {
    timedOut_ = false;
    if (timeouts_ > 0) notice = "cmd_vel heard again";
  }
  if (timedOut_) target_ = {};
  setpoint_ = limit(target_, dt);
  core::Velocity actual = setpoint_;
  if (!params_.ideal) {
    const double f = 1.0 - std::exp(-dt / params_.lag);
    actual = {truth_.v + f * (setpoint_.v - truth_.v), truth_.omega + f * (setpoint_.omega - truth_.omega)};
  }
  // A motor that has settled is at rest, not creeping at 1e-12 m/s.
  if (setpoint_.v == 0.0 && std::abs(actual.v) < 1e-4) actual.v = 0.0;
  if (setpoint_.omega == 0.0 && std::abs(actual.omega) < 1e-4) actual.omega = 0.0;
  const core::State before = truth_;
  truth_ = core::integrate(truth_, actual, dt);
  truth_.v = actual.v;
  truth_.omega = actual.omega;
  if (timedOut_ && timeouts_ > 0 && !restAfterTimeout_ && truth_.v == 0.0 && truth_.omega == 0.0) {
    restAfterTimeout_ = true;
    notice =
        "at rest, braked on its own " + std::to_string(now + dt - lastHeard_) + " s after the last command";
  }
  if (!timedOut_) restAfterTimeout_ = false;
  if (params_.ideal) {
    const core::Pose2 p = core::compose(core::inverse(core::poseOf(start_)), core::poseOf(truth_));
    odom_ = {p.x, p.y, p.theta, truth_.v, truth_.omega};
    return;
  }
  // The wheels' true increments, then what the encoders make of them.
  const double ds = 0.5 * (before.v + actual.v) * dt;
  const double dth = 0.5 * (before.omega + actual.omega) * dt;
  const double half = 0.5 * params_.wheelSeparation;
  double dl = ds - dth * half, dr = ds + dth * half;
  dl = dl * (1.0 + params_.leftScaleError) + params_.encoderNoise * std::abs(dl) * noise_(rng_);
  dr = dr * (1.0 + params_.rightScaleError) + params_.encoderNoise * std::abs(dr) * noise_(rng_);
  const double mds = 0.5 * (dl + dr), mdth = (dr - dl) / params_.wheelSeparation;
  const double mid = odom_.theta + 0.5 * mdth;
  odom_.x += mds * std::cos(mid);
  odom_.y += mds * std::sin(mid);
  odom_.theta = core::wrapAngle(odom_.theta + mdth);
  odom_.v = mds / dt;
  odom_.omega = mdth / dt;
}

double BaseModel::odometryError() const {
  const core::Pose2 t = core::compose(core::inverse(core::poseOf(start_)), core::poseOf(truth_));
  return std::hypot(t.x - odom_.x, t.y - odom_.y);
}

}  // namespace dtrrt::sim
