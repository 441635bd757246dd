#include "dtrrt/localization/pose_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace dtrrt::localization {

namespace {
bool nonNegativeFinite(double v) {
  return std::isfinite(v) && v >= 0.0;
}
}  // namespace

Expected<void> validate(const NoiseParams& p) {
  std::ostringstream os;
  if (!nonNegativeFinite(p.sigma_xy)) {
    os << "sigma_xy must be >= 0 and finite; ";
  }
  if (!nonNegativeFinite(p.sigma_theta)) {
    os << "sigma_theta must be >= 0 and finite; ";
  }
  if (!nonNegativeFinite(p.latency_s) || p.latency_s > 10.0) {
    os << "latency_s must be in [0, 10]; ";
  }
  if (!nonNegativeFinite(p.rate_hz) || p.rate_hz > 10000.0) {
    os << "rate_hz must be in [0, 10000]; ";
  }
  if (p.frame_id.empty() || p.frame_id.size() > 256) {
    os << "frame_id must have 1..256 characters; ";
  }
  return failIfAny(os.str());
}

double wrapAngle(double angle) {
  const double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle + std::numbers::pi, two_pi);
  if (a < 0.0) {
    a += two_pi;
  }
  return a - std::numbers::pi;
}

PoseEstimator::PoseEstimator(NoiseParams params) : params_(std::move(params)), rng_(params_.seed) {
  if (params_.rate_hz > 0.0) {
    period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / params_.rate_hz));
  }
}

bool PoseEstimator::keepForRate(std::int64_t now_ns) {
  if (period_ns_ == 0) {
    return true;
  }
  if (next_keep_ns_ && now_ns < *next_keep_ns_) {
    return false;
  }
  // Advance by whole periods so the mean rate is exact under arrival jitter, but do not let a long gap in the
  // input build a backlog that would then be emitted as a burst.
  if (!next_keep_ns_ || now_ns - *next_keep_ns_ >= period_ns_) {
    next_keep_ns_ = now_ns + period_ns_;
  } else {
    *next_keep_ns_ += period_ns_;
  }
  return true;
}

PoseEstimator::Verdict PoseEstimator::addTruth(const TruthSample& truth, std::int64_t now_ns) {
  if (!std::isfinite(truth.x) || !std::isfinite(truth.y) || !std::isfinite(truth.theta)) {
    return Verdict::kNotFinite;
  }
  if (!keepForRate(now_ns)) {
    return Verdict::kDecimated;
  }
  PoseSample s;
  s.stamp_ns = truth.stamp_ns;
  s.x = truth.x + params_.sigma_xy * unit_(rng_);
  s.y = truth.y + params_.sigma_xy * unit_(rng_);
  s.theta = wrapAngle(truth.theta + params_.sigma_theta * unit_(rng_));
  s.covariance[0] = params_.sigma_xy * params_.sigma_xy;
  s.covariance[7] = params_.sigma_xy * params_.sigma_xy;
  s.covariance[35] = params_.sigma_theta * params_.sigma_theta;
  s.frame_id = params_.frame_id;
  const auto latency_ns = static_cast<std::int64_t>(std::llround(params_.latency_s * 1e9));
  // Keep the queue ordered by due time even if a caller's clock steps back.
  const std::int64_t due =
      queue_.empty() ? now_ns + latency_ns : std::max(now_ns + latency_ns, queue_.back().due_ns);
  queue_.push_back({due, std::move(s)});
  return Verdict::kQueued;
}

std::vector<PoseSample> PoseEstimator::popDue(std::int64_t now_ns) {
  std::vector<PoseSample> due;
  while (!queue_.empty() && queue_.front().due_ns <= now_ns) {
    due.push_back(std::move(queue_.front().sample));
    due.back().receive_time_ns = now_ns;
    queue_.pop_front();
  }
  return due;
}

std::optional<std::int64_t> PoseEstimator::nextDue() const {
  if (queue_.empty()) {
    return std::nullopt;
  }
  return queue_.front().due_ns;
}

}  // namespace dtrrt::localization
