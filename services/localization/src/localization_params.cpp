#include "localization_params.hpp"

#include <cmath>
#include <sstream>

#include "dtrrt/localization/replay_schedule.hpp"

namespace dtrrt::localization {

void bindParams(runtime::ParamBinder& b, LocalizationParams& p) {
  b.add("topics.ground_truth", p.truth_topic, "simulator ground truth (nav_msgs/Odometry), live mode");
  b.add("topics.pose", p.pose_topic, "published pose estimate (PoseWithCovarianceStamped)");
  b.add("noise.sigma_xy", p.noise.sigma_xy, "Gaussian noise on x and y, m (std dev)");
  b.add("noise.sigma_theta", p.noise.sigma_theta, "Gaussian noise on theta, rad (std dev)");
  b.add("noise.latency_s", p.noise.latency_s, "delay from ground truth to publication, s");
  b.add("noise.rate_hz", p.noise.rate_hz, "output rate, Hz (0: every ground-truth sample)");
  b.add("noise.seed", p.noise.seed, "seed of the noise RNG");
  b.add("frame_id", p.noise.frame_id, "frame_id of the published pose (live mode)");
  b.add("record", p.record_file, "live mode: write the published poses to this log", "--record");
  b.add("replay", p.replay_file, "replay this log instead of live estimates", "--replay");
  b.add("replay_rate", p.replay_rate, "replay speed factor (2: twice as fast)", "--rate");
  b.add("replay_min_subscribers", p.replay_min_subscribers, "replay waits for this many pose subscribers");
  b.add("replay_wait_s", p.replay_wait_s, "longest wait for those subscribers, s (then replays anyway)");
  b.add("replay_settle_s", p.replay_settle_s, "extra wait after they matched, s");
  b.add("replay_restamp", p.replay_restamp, "shift stamps so the first replayed one is now");
  b.add("replay_exit_when_done", p.replay_exit_when_done, "exit when the log ends (false: stay up idle)");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
}

Expected<void> validate(const LocalizationParams& p) {
  std::ostringstream os;
  os << validate(p.noise).error();
  if (!p.record_file.empty() && !p.replay_file.empty()) {
    os << "--record and --replay exclude each other; ";
  }
  if (const auto why = validateRate(p.replay_rate); !why) {
    os << why.error() << "; ";
  }
  if (p.replay_min_subscribers < 0) {
    os << "replay_min_subscribers must be >= 0; ";
  }
  auto seconds_ok = [](double s) { return std::isfinite(s) && s >= 0.0 && s <= 3600.0; };
  if (!seconds_ok(p.replay_wait_s)) {
    os << "replay_wait_s must be in [0, 3600]; ";
  }
  if (!seconds_ok(p.replay_settle_s)) {
    os << "replay_settle_s must be in [0, 3600]; ";
  }
  return failIfAny(os.str());
}

}  // namespace dtrrt::localization
