// map -> odom, the transform a localizer publishes on tf: the estimated pose in the map composed with the
// inverse of the odometry pose at the same time, so that map -> odom -> base_link is the estimate.
#pragma once

#include <cmath>
#include <cstdint>
#include <deque>
#include <optional>

namespace dtrrt::localization {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// map <- odom from map <- base (the estimate) and odom <- base (odometry), both at one time.
inline Pose2 mapToOdom(const Pose2& inMap, const Pose2& inOdom) {
  const double th = inMap.theta - inOdom.theta;
  const double c = std::cos(th), s = std::sin(th);
  return {inMap.x - (c * inOdom.x - s * inOdom.y), inMap.y - (s * inOdom.x + c * inOdom.y),
          std::atan2(std::sin(th), std::cos(th))};
}

/// The last couple of seconds of odometry, to find the sample taken when an estimate's pose was.
class OdomHistory {
 public:
  void add(std::int64_t stampNs, const Pose2& pose) {
    if (!samples_.empty() && stampNs < samples_.back().first) samples_.clear();  // the clock went back
    samples_.emplace_back(stampNs, pose);
    while (samples_.size() > 1 && samples_.front().first < stampNs - kKeepNs) samples_.pop_front();
  }
  /// The sample nearest `stampNs`, if one is within `toleranceNs` of it.
  std::optional<Pose2> at(std::int64_t stampNs, std::int64_t toleranceNs) const {
    std::optional<Pose2> best;
    std::int64_t bestGap = toleranceNs + 1;
    for (const auto& [t, p] : samples_) {
      const std::int64_t gap = t > stampNs ? t - stampNs : stampNs - t;
      if (gap < bestGap) {
        bestGap = gap;
        best = p;
      }
    }
    return best;
  }

 private:
  static constexpr std::int64_t kKeepNs = 2'000'000'000;
  std::deque<std::pair<std::int64_t, Pose2>> samples_;
};

}  // namespace dtrrt::localization
