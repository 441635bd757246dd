#pragma once
// The robot obeys one planner. The first writer of trajectories it hears becomes the one it follows; samples
// of any other writer are ignored and counted, until the followed writer has been silent for the stale
// period (it died or was stopped: the robot is braking by then), when the next writer heard takes over.
// A second planner started by mistake in the same namespace therefore cannot steer the robot.
#include <cstdint>
#include <map>
#include <optional>

namespace dtrrt::controller {

template <class WriterKey>
class WriterBinding {
 public:
  explicit WriterBinding(double stalePeriod, double forgetAfter = 3.0)
      : stalePeriod_(stalePeriod), forgetAfter_(forgetAfter) {}

  /// True when a sample of `writer` heard at `now` is to be followed.
  bool admit(const WriterKey& writer, double now) {
    heard_[writer] = now;
    if (!bound_ || (*bound_ != writer && now - boundHeard_ > stalePeriod_)) {
      switchedOver_ = bound_.has_value();
      bound_ = writer;
    }
    if (*bound_ == writer) {
      boundHeard_ = now;
      return true;
    }
    ++ignored_;
    return false;
  }

  /// Distinct writers heard in the last `forgetAfter` seconds, the followed one included.
  std::uint32_t writersHeard(double now) {
    for (auto it = heard_.begin(); it != heard_.end();) {
      it = now - it->second > forgetAfter_ ? heard_.erase(it) : std::next(it);
    }
    return static_cast<std::uint32_t>(heard_.size());
  }
  bool isBound(const WriterKey& writer) const { return bound_ && *bound_ == writer; }
  std::uint64_t ignored() const { return ignored_; }
  /// True once the followed writer was replaced after it fell silent.
  bool switchedOver() const { return switchedOver_; }

 private:
  double stalePeriod_;
  double forgetAfter_;
  std::optional<WriterKey> bound_;
  double boundHeard_ = 0.0;
  std::map<WriterKey, double> heard_;
  std::uint64_t ignored_ = 0;
  bool switchedOver_ = false;
};

}  // namespace dtrrt::controller
