// Every parameter of the localization process, with its default, in one struct.
#pragma once

#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/localization/pose_estimator.hpp"
#include "dtrrt/runtime/param_binder.hpp"

namespace dtrrt::localization {

struct LocalizationParams {
  std::string truth_topic = "ground_truth";  // nav_msgs/Odometry from the simulator (live mode)
  std::string pose_topic = "pose";           // geometry_msgs/PoseWithCovarianceStamped out
  NoiseParams noise;
  std::string record_file;   // live mode: also write what is published to this log
  std::string replay_file;   // set: replay mode, publish this log instead of live estimates
  double replay_rate = 1.0;  // replay speed factor
  // Before the first replayed sample: wait up to wait_s for min_subscribers, then settle_s more, because a
  // best-effort sample sent before the reader has matched the writer is lost.
  int replay_min_subscribers = 1;
  double replay_wait_s = 5.0;
  double replay_settle_s = 0.3;
  bool replay_restamp = false;        // shift stamps so that the first one is "now" (intervals kept)
  bool replay_exit_when_done = true;  // false: stay up (idle) after the log ends, e.g. under a launcher
  std::string log_level = "info";
};

void bindParams(runtime::ParamBinder& binder, LocalizationParams& p);
Expected<void> validate(const LocalizationParams& p);

}  // namespace dtrrt::localization
