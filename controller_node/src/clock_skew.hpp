#pragma once
// Detects a planner whose clock disagrees with the robot's. A trajectory is timed on the planner's clock
// (its stamp is the planner's time of publication), so `arrival - stamp` on the robot is the transport
// latency plus the clock offset. Latency is never negative and is small for most samples even on a lossy
// link, so the smallest value over a short window estimates the offset; a single late sample (a retransmit,
// the first one after a cut) does not move it.
#include <deque>
#include <optional>
#include <string>

namespace dtrrt::controller {

class ClockSkewMonitor {
 public:
  /// `bound`: the largest offset (s, either sign) that is still followed; `window`: s of samples kept.
  ClockSkewMonitor(double bound, double window) : bound_(bound), window_(window) {}

  /// One trajectory stamped `stamp` (planner clock) arrived at `arrival` (robot clock).
  void observe(double arrival, double stamp);
  /// Robot clock minus planner clock plus the least latency, over the window; empty before any sample.
  std::optional<double> offset() const;
  bool skewed() const;
  /// Why trajectories are refused, naming the offset and the bound; empty when not skewed.
  std::string reason() const;
  double bound() const { return bound_; }

 private:
  struct Sample {
    double arrival;
    double offset;
  };
  double bound_;
  double window_;
  std::deque<Sample> samples_;
};

}  // namespace dtrrt::controller
