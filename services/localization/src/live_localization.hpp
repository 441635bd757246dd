// Live mode: ground truth in, a noisy, late, decimated estimate out on `pose`, optionally recorded.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/localization/map_to_odom.hpp"
#include "dtrrt/localization/pose_estimator.hpp"
#include "dtrrt/localization/pose_log.hpp"
#include "dtrrt/runtime/motion_gate.hpp"
#include "dtrrt/runtime/refusal_counter.hpp"
#include "dtrrt/runtime/throttled_log.hpp"
#include "dtrrt/transport/transport.hpp"
#include "localization_params.hpp"

namespace dtrrt::localization {

class LiveLocalization {
 public:
  LiveLocalization(LocalizationParams params, std::unique_ptr<transport::Participant> participant);

  // Opens the log (when recording) and creates the endpoints. Returns an error message, empty on success.
  Expected<void> start();
  // Publishes estimates as they fall due, until a stop is requested.
  void run();

 private:
  void onTruth(const msgs::nav_msgs::Odometry& msg);
  void onOdom(const msgs::nav_msgs::Odometry& msg);
  void publish(const PoseSample& sample);
  void publishMapToOdom(const PoseSample& sample);
  void publishStatus();

  LocalizationParams params_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<PoseLogWriter> recorder_;
  std::mutex mutex_;  // guards estimator_: the DDS callback feeds it, the main loop drains it
  PoseEstimator estimator_;
  std::uint64_t published_ = 0;
  runtime::ThrottledLog warnings_;    // what this node failed to do
  runtime::RefusalCounter refusals_;  // inputs it ignored, per input and reason, for localization_status
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::NodeStatus>> status_pub_;
  std::unique_ptr<transport::Publisher<msgs::geometry_msgs::PoseWithCovarianceStamped>> pose_pub_;
  std::unique_ptr<transport::Subscriber<msgs::nav_msgs::Odometry>> truth_sub_;
  std::mutex odom_mutex_;  // guards odom_: the odometry callback fills it, the main loop reads it
  OdomHistory odom_;
  runtime::MotionGate odom_gate_;
  std::string odom_frame_;
  std::unique_ptr<transport::Publisher<msgs::tf2_msgs::TFMessage>> tf_pub_;
  std::unique_ptr<transport::Subscriber<msgs::nav_msgs::Odometry>> odom_sub_;
};

// Replay mode: publishes a log with its original timing (or scaled by --rate). Returns the exit code.
int runReplay(const LocalizationParams& params, transport::Participant& participant);

}  // namespace dtrrt::localization
