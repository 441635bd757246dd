// Odometry and pose estimates describe one robot whose speed and turn rate are bounded. A step between two
// samples that those limits cannot explain (a 100 m jump) is refused, with the reason. A source that keeps
// reporting from the new place, consistently, for `adopt_after` samples is taken as relocalised (an odometry
// reset, a new initial pose) and said so: one bad sample must not lock a robot out forever, and a real
// relocalisation must not be silent either.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace dtrrt::runtime {

class MotionGate {
 public:
  struct Limits {
    double max_speed = 2.0;      // m/s
    double max_turn_rate = 3.2;  // rad/s
    double slack_m = 0.5;        // noise and corrections a step may add
    double slack_rad = 0.6;
    int adopt_after = 10;  // consistent samples from a new place before it is taken
  };
  enum class Verdict { kAccepted, kRefused, kRelocalised };
  struct Result {
    Verdict verdict = Verdict::kAccepted;
    std::string reason;  // for kRefused and kRelocalised
    bool accepted() const { return verdict != Verdict::kRefused; }
  };

  MotionGate() = default;
  explicit MotionGate(Limits limits) : limits_(limits) {}

  /// `stamp` is the sample's own time (s); what matters is the difference between samples.
  Result check(double x, double y, double yaw, double stamp) {
    if (!has_) return adopt(x, y, yaw, stamp, Verdict::kAccepted, {});
    if (explained(last_, x, y, yaw, stamp)) {
      candidates_ = 0;
      return adopt(x, y, yaw, stamp, Verdict::kAccepted, {});
    }
    candidates_ = candidates_ > 0 && explained(candidate_, x, y, yaw, stamp) ? candidates_ + 1 : 1;
    candidate_ = {x, y, yaw, stamp};
    const double d = std::hypot(x - last_.x, y - last_.y);
    if (candidates_ >= limits_.adopt_after) {
      candidates_ = 0;
      return adopt(x, y, yaw, stamp, Verdict::kRelocalised,
                   "relocalised: " + fmt(d) + " m from the last position, consistently for " +
                       std::to_string(limits_.adopt_after) + " samples");
    }
    Result r;
    r.verdict = Verdict::kRefused;
    r.reason = "jump of " + fmt(d) + " m and " + fmt(std::abs(angleDiff(yaw, last_.yaw))) + " rad in " +
               fmt(std::abs(stamp - last_.stamp)) + " s, more than the robot's limits allow";
    return r;
  }

 private:
  struct Sample {
    double x = 0, y = 0, yaw = 0, stamp = 0;
  };

  static double angleDiff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }
  static std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
  }
  bool explained(const Sample& from, double x, double y, double yaw, double stamp) const {
    const double dt = std::abs(stamp - from.stamp);
    const double dyaw = std::abs(angleDiff(yaw, from.yaw));
    return std::hypot(x - from.x, y - from.y) <= limits_.max_speed * dt + limits_.slack_m &&
           dyaw <= limits_.max_turn_rate * dt + limits_.slack_rad;
  }
  Result adopt(double x, double y, double yaw, double stamp, Verdict v, std::string reason) {
    last_ = {x, y, yaw, stamp};
    has_ = true;
    return Result{v, std::move(reason)};
  }

  Limits limits_;
  bool has_ = false;
  Sample last_;
  Sample candidate_;
  int candidates_ = 0;
};

}  // namespace dtrrt::runtime
