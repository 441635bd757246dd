#include "clock_skew.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace dtrrt::controller {

void ClockSkewMonitor::observe(double arrival, double stamp) {
  if (!std::isfinite(arrival) || !std::isfinite(stamp)) return;
  samples_.push_back({arrival, arrival - stamp});
  while (samples_.size() > 1 && samples_.front().arrival < arrival - window_) samples_.pop_front();
  // A clock that steps back leaves samples "from the future" of the window: they would never expire.
  while (samples_.size() > 1 && samples_.front().arrival > arrival) samples_.pop_front();
}

std::optional<double> ClockSkewMonitor::offset() const {
  if (samples_.empty()) return std::nullopt;
  return std::min_element(samples_.begin(), samples_.end(),
                          [](const Sample& a, const Sample& b) { return a.offset < b.offset; })
      ->offset;
}

bool ClockSkewMonitor::skewed() const {
  const auto o = offset();
  return o && std::abs(*o) > bound_;
}

std::string ClockSkewMonitor::reason() const {
  if (!skewed()) return {};
  const double o = *offset();
  return fmt::format(
      "clock skew: trajectory stamps are {:.3f} s {} the robot's clock (bound {:.3f} s); not following "
      "mistimed trajectories: synchronise the clocks (chrony, PTP)",
      std::abs(o), o > 0.0 ? "behind" : "ahead of", bound_);
}

}  // namespace dtrrt::controller
