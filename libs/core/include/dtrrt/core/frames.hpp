#pragma once
// Planar frames as tf and REP 105 chain them (map -> odom -> base_link), and a short history of poses to
// find where the robot was when a sensor reading was taken.
#include <cmath>
#include <cstdint>
#include <deque>
#include <optional>

#include "dtrrt/core/types.hpp"

namespace dtrrt::core {

/// `b`, given in the frame whose pose is `a`, in `a`'s parent frame: parent <- a <- b.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.theta + b.theta)};
}

/// The parent's pose in the frame whose pose is `a`.
inline Pose2 inverse(const Pose2& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-(c * a.x + s * a.y), s * a.x - c * a.y, wrapAngle(-a.theta)};
}

/// map <- odom from map <- base (an estimate) and odom <- base (odometry), both at one time.
inline Pose2 mapToOdom(const Pose2& inMap, const Pose2& inOdom) {
  return compose(inMap, inverse(inOdom));
}

inline Pose2 poseOf(const State& s) {
  return {s.x, s.y, s.theta};
}

/// The last couple of seconds of poses (odometry), by stamp in nanoseconds.
class PoseHistory {
 public:
  explicit PoseHistory(std::int64_t keepNs = 2'000'000'000) : keepNs_(keepNs) {}

  void add(std::int64_t stampNs, const Pose2& pose) {
    if (!samples_.empty() && stampNs < samples_.back().first) samples_.clear();  // the clock went back
    samples_.emplace_back(stampNs, pose);
    while (samples_.size() > 1 && samples_.front().first < stampNs - keepNs_) samples_.pop_front();
  }
  /// The sample nearest `stampNs`, if one is within `toleranceNs` of it.
  std::optional<Pose2> at(std::int64_t stampNs, std::int64_t toleranceNs) const {
    std::optional<Pose2> best;
    std::int64_t bestGap = toleranceNs + 1;
    for (const auto& [t, p] : samples_) {
      const std::int64_t gap = t > stampNs ? t - stampNs : stampNs - t;
      if (gap <= bestGap) {  // the later of two as near
        bestGap = gap;
        best = p;
      }
    }
    return best;
  }
  /// Linear between the two samples around `stampNs` (heading along the shorter arc); the nearest end
  /// outside them, if within `toleranceNs`.
  std::optional<Pose2> interpolate(std::int64_t stampNs, std::int64_t toleranceNs) const {
    // From the newest pair back: of samples with one stamp, the latest is the one that counts.
    for (std::size_t k = samples_.size(); k-- > 1;) {
      const auto& [t0, a] = samples_[k - 1];
      const auto& [t1, b] = samples_[k];
      if (stampNs < t0 || stampNs > t1) continue;
      const double f = t1 > t0 ? static_cast<double>(stampNs - t0) / static_cast<double>(t1 - t0) : 1.0;
      return Pose2{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
                   wrapAngle(a.theta + f * wrapAngle(b.theta - a.theta))};
    }
    return at(stampNs, toleranceNs);
  }
  bool empty() const { return samples_.empty(); }

 private:
  std::int64_t keepNs_;
  std::deque<std::pair<std::int64_t, Pose2>> samples_;
};

/// REP 105's chain for one robot: odometry (odom <- base, continuous, drifting) composed with the latest
/// map <- odom from a localization (which may jump). With `odometryOnly` the odom frame is the map.
class FrameChain {
 public:
  explicit FrameChain(bool odometryOnly = false) : odometryOnly_(odometryOnly) {}

  void addOdometry(double stamp, const State& inOdom) {
    odom_ = inOdom;
    odomStamp_ = stamp;
    history_.add(nanos(stamp), poseOf(inOdom));
  }
  void setMapToOdom(const Pose2& mapToOdom, double stamp) {
    mapToOdom_ = mapToOdom;
    mapToOdomStamp_ = stamp;
  }
  bool hasOdometry() const { return odom_.has_value(); }
  bool placeable() const { return odom_ && (odometryOnly_ || mapToOdom_); }
  const std::optional<State>& odometry() const { return odom_; }
  double odometryStamp() const { return odomStamp_; }
  const std::optional<Pose2>& mapToOdom() const { return mapToOdom_; }
  double mapToOdomStamp() const { return mapToOdomStamp_; }
  /// `p` in odom, in the map frame (with the latest map <- odom).
  Pose2 toMap(const Pose2& p) const { return odometryOnly_ || !mapToOdom_ ? p : compose(*mapToOdom_, p); }
  /// The latest odometry in the map frame, velocities as odometry has them.
  std::optional<State> latest() const {
    if (!placeable()) return std::nullopt;
    State s = *odom_;
    const Pose2 p = toMap(poseOf(s));
    s.x = p.x;
    s.y = p.y;
    s.theta = p.theta;
    return s;
  }
  /// Where odometry had the base at `stamp` (in odom), interpolated as at() is.
  std::optional<Pose2> odometryAt(double stamp, double tolerance) const {
    return history_.interpolate(nanos(stamp), nanos(tolerance));
  }
  /// Where the base was at `stamp` in the map frame: odometry interpolated there (the nearest sample within
  /// `tolerance` s outside its span), then the latest map <- odom.
  std::optional<Pose2> at(double stamp, double tolerance) const {
    if (!placeable()) return std::nullopt;
    const auto inOdom = history_.interpolate(nanos(stamp), nanos(tolerance));
    if (!inOdom) return std::nullopt;
    return toMap(*inOdom);
  }

 private:
  static std::int64_t nanos(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
  bool odometryOnly_;
  std::optional<State> odom_;
  double odomStamp_ = 0.0;
  std::optional<Pose2> mapToOdom_;
  double mapToOdomStamp_ = 0.0;
  PoseHistory history_;
};

}  // namespace dtrrt::core
