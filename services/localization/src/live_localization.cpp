#include "live_localization.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "dtrrt/runtime/node_runtime.hpp"
#include "localization_adapter.hpp"

namespace dtrrt::localization {

namespace {

std::chrono::steady_clock::time_point steadyAt(std::int64_t ns) {
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(ns));
}

std::string describe(const NoiseParams& n) {
  std::ostringstream os;
  os << "localization live, seed " << n.seed << ", sigma_xy " << n.sigma_xy << ", sigma_theta "
     << n.sigma_theta << ", latency_s " << n.latency_s << ", rate_hz " << n.rate_hz;
  return os.str();
}

}  // namespace

LiveLocalization::LiveLocalization(LocalizationParams params,
                                   std::unique_ptr<transport::Participant> participant)
    : params_(std::move(params)), participant_(std::move(participant)), estimator_(params_.noise) {}

Expected<void> LiveLocalization::start() {
  if (!params_.record_file.empty()) {
    recorder_ = std::make_unique<PoseLogWriter>(params_.record_file, describe(params_.noise));
    if (!recorder_->ok()) {
      return Error{"cannot record: " + recorder_->error()};
    }
  }
  auto pub = participant_->createPublisher<msgs::geometry_msgs::PoseWithCovarianceStamped>(
      params_.pose_topic, transport::QosProfile::kSensor);
  if (!pub) {
    return Error{"cannot create pose publisher: " + pub.error()};
  }
  pose_pub_ = std::move(pub.value());
  auto sub = participant_->createSubscriber<msgs::nav_msgs::Odometry>(
      params_.truth_topic, transport::QosProfile::kSensor, [this](const auto& msg) { onTruth(msg); });
  if (!sub) {
    return Error{"cannot create ground-truth subscriber: " + sub.error()};
  }
  truth_sub_ = std::move(sub.value());
  // map -> odom on tf, as a localizer publishes it (reliable, volatile: ROS 2's tf broadcaster QoS).
  auto status = participant_->createPublisher<msgs::dtrrt_msgs::NodeStatus>("localization_status",
                                                                          transport::QosProfile::kSensor);
  if (!status) return Error{"cannot create localization_status publisher: " + status.error()};
  status_pub_ = std::move(status.value());
  auto tf = participant_->createPublisher<msgs::tf2_msgs::TFMessage>("tf", transport::QosProfile::kCommand);
  auto odom = participant_->createSubscriber<msgs::nav_msgs::Odometry>(
      "odom", transport::QosProfile::kSensor, [this](const auto& msg) { onOdom(msg); });
  if (!tf || !odom)
    return Error{"cannot create the tf publisher or odom subscriber: " + tf.error() + odom.error()};
  tf_pub_ = std::move(tf.value());
  odom_sub_ = std::move(odom.value());
  spdlog::info("ready: live, {} -> {} ({}){}", truth_sub_->topic(), pose_pub_->topic(),
               describe(params_.noise), recorder_ ? ", recording to " + params_.record_file : "");
  return {};
}

void LiveLocalization::onTruth(const msgs::nav_msgs::Odometry& msg) {
  PoseEstimator::Verdict verdict = PoseEstimator::Verdict::kQueued;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    verdict = estimator_.addTruth(toTruth(msg), runtime::steadyNowNs());
  }
  if (verdict == PoseEstimator::Verdict::kNotFinite) {
    refusals_.note("ground_truth", "the pose is not finite (or has a zero quaternion)", "ignored");
  } else if (verdict == PoseEstimator::Verdict::kQueued) {
    runtime::wakeSleepers();  // the main loop may be sleeping with nothing queued
  }
}

void LiveLocalization::onOdom(const msgs::nav_msgs::Odometry& msg) {
  const TruthSample o = toTruth(msg);
  if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.theta)) {
    refusals_.note("odom", "the pose is not finite (or has a zero quaternion)", "ignored");
    return;
  }
  std::lock_guard<std::mutex> lock(odom_mutex_);
  // A jump the robot cannot make would put map -> odom wherever the bad sample says.
  const auto gate = odom_gate_.check(o.x, o.y, o.theta, 1e-9 * static_cast<double>(o.stamp_ns));
  if (!gate.reason.empty()) refusals_.note("odom", gate.reason, gate.accepted() ? "taken" : "ignored");
  if (!gate.accepted()) return;
  odom_.add(o.stamp_ns, {o.x, o.y, o.theta});
  odom_frame_ = msg.header.frame_id;
}

void LiveLocalization::publishMapToOdom(const PoseSample& sample) {
  std::optional<Pose2> odom;
  std::string frame;
  {
    std::lock_guard<std::mutex> lock(odom_mutex_);
    odom = odom_.at(sample.stamp_ns, 50'000'000);  // odometry comes at 50 Hz
    frame = odom_frame_;
  }
  if (!odom || frame.empty()) return;  // no odometry of that time: nothing to anchor the map to
  const Pose2 t = mapToOdom({sample.x, sample.y, sample.theta}, *odom);
  msgs::tf2_msgs::TFMessage msg;
  auto& ts = msg.transforms.emplace_back();
  ts.header.stamp = runtime::fromNs(sample.stamp_ns);
  ts.header.frame_id = sample.frame_id;
  ts.child_frame_id = frame;
  ts.transform.translation.x = t.x;
  ts.transform.translation.y = t.y;
  ts.transform.rotation = runtime::quaternionFromYaw(t.theta);
  if (const auto status = tf_pub_->publish(msg); !status) {
    warnings_.warn("tf", "publishing map -> odom failed: " + status.error());
  }
}

void LiveLocalization::publish(const PoseSample& sample) {
  publishMapToOdom(sample);
  if (const auto status = pose_pub_->publish(toPoseMessage(sample)); !status) {
    warnings_.warn("publish", "publishing a pose failed: " + status.error());
    return;
  }
  ++published_;
  if (recorder_ && recorder_->ok() && !recorder_->write(sample)) {
    spdlog::error("recording stopped: {}", recorder_->error());
  }
}

void LiveLocalization::publishStatus() {
  msgs::dtrrt_msgs::NodeStatus s;
  s.header.stamp = runtime::wallNow();
  s.node = "localization";
  s.refused_inputs = refusals_.total();
  s.last_refusal = refusals_.last().substr(0, 255);
  s.refusals = refusals_.counts();
  if (auto st = status_pub_->publish(s); !st) warnings_.warn("status", "localization_status not sent: " + st.error());
}

void LiveLocalization::run() {
  constexpr std::int64_t kIdleNs = 200'000'000;  // re-check now and then even with nothing queued
  auto next_stats = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto next_status = std::chrono::steady_clock::now();
  for (;;) {
    std::optional<std::int64_t> due;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      due = estimator_.nextDue();
    }
    if (!runtime::sleepUntil(steadyAt(due.value_or(runtime::steadyNowNs() + kIdleNs)))) {
      break;
    }
    std::vector<PoseSample> ready;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ready = estimator_.popDue(runtime::steadyNowNs());
    }
    for (const auto& sample : ready) {
      publish(sample);
    }
    if (std::chrono::steady_clock::now() >= next_status) {
      next_status = std::chrono::steady_clock::now() + std::chrono::seconds(1);
      publishStatus();
    }
    if (std::chrono::steady_clock::now() >= next_stats) {
      next_stats += std::chrono::seconds(10);
      spdlog::info("poses published {}{}", published_,
                   recorder_ ? ", recorded " + std::to_string(recorder_->written()) : "");
    }
  }
  spdlog::info("stopped after {} poses{}", published_,
               recorder_ ? ", " + std::to_string(recorder_->written()) + " recorded" : "");
}

}  // namespace dtrrt::localization
