// The multi-process localization tests' shared parts: a participant that plays the simulator's ground truth
// and collects what localization publishes, and the localization binary started on the same domain.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dtrrt/localization/pose_sample.hpp"
#include "dtrrt/proc/child_process.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/transport.hpp"
#include "localization_adapter.hpp"

namespace dtrrt::localization {

using namespace std::chrono_literals;
namespace tp = dtrrt::transport;
using PoseMsg = msgs::geometry_msgs::PoseWithCovarianceStamped;

class Collector {
 public:
  void add(const PoseMsg& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.push_back(fromPoseMessage(msg, runtime::steadyNowNs()));
  }
  std::vector<PoseSample> samples() {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.clear();
  }

 private:
  std::mutex mutex_;
  std::vector<PoseSample> samples_;
};

// A test participant on `domain` that publishes ground truth and collects `pose`, with the localization
// binary started on the same domain. Each test file passes its own domain, so that files run in parallel.
class LocalizationProcessTest : public ::testing::Test {
 protected:
  LocalizationProcessTest(int domain, std::string name) : domain_(domain), name_(std::move(name)) {}

  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("dtrrt_" + name_ + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    tp::TransportOptions options;
    options.domain = domain_;
    options.participant_name = "test_" + name_;
    auto participant = tp::Participant::create(options);
    ASSERT_TRUE(participant) << participant.error();
    participant_ = std::move(participant.value());
    auto truth =
        participant_->createPublisher<msgs::nav_msgs::Odometry>("ground_truth", tp::QosProfile::kSensor);
    ASSERT_TRUE(truth) << truth.error();
    truth_pub_ = std::move(truth.value());
    auto sub = participant_->createSubscriber<PoseMsg>("pose", tp::QosProfile::kSensor,
                                                       [this](const PoseMsg& m) { received_.add(m); });
    ASSERT_TRUE(sub) << sub.error();
    pose_sub_ = std::move(sub.value());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A robot driving a circle, at 100 Hz, for `duration`.
  void publishGroundTruth(std::chrono::milliseconds duration) {
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    for (int i = 0; std::chrono::steady_clock::now() - start < duration; ++i) {
      msgs::nav_msgs::Odometry odom;
      odom.header.stamp = runtime::fromNs(1'000'000'000LL + i * 10'000'000LL);
      odom.header.frame_id = "map";
      const double a = 0.01 * i;
      odom.pose.pose.position.x = 5.0 + 2.0 * std::cos(a);
      odom.pose.pose.position.y = 5.0 + 2.0 * std::sin(a);
      odom.pose.pose.orientation = runtime::quaternionFromYaw(a + M_PI / 2);
      ASSERT_TRUE(truth_pub_->publish(odom));
      next += 10ms;
      std::this_thread::sleep_until(next);
    }
  }

  std::unique_ptr<proc::ChildProcess> startNode(const std::vector<std::string>& args) {
    std::vector<std::string> argv{DTRRT_LOCALIZATION_BIN, "--domain", std::to_string(domain_)};
    argv.insert(argv.end(), args.begin(), args.end());
    auto c = proc::ChildProcess::spawn(argv);
    EXPECT_NE(c, nullptr);
    return c;
  }

  // Starts a replay and lets it begin only once the collecting reader has matched the replay's writer. The
  // writer seeing a reader does not mean the reader sees the writer yet, and best-effort samples sent in
  // between are lost; so the replay waits for two subscribers, and the second (a gate) is created only after
  // the collector has matched. No timing guess is involved.
  std::unique_ptr<proc::ChildProcess> startReplay(std::vector<std::string> args) {
    args.insert(args.end(), {"--replay-min-subscribers", "2", "--replay-wait-s", "60"});
    return startNode(args);
  }
  void openGate(proc::ChildProcess& node) {
    EXPECT_TRUE(node.waitForLine("ready", 20s)) << node.output();
    const auto give_up = std::chrono::steady_clock::now() + 30s;
    while (pose_sub_->matchedCount() < 1 && std::chrono::steady_clock::now() < give_up && node.running()) {
      std::this_thread::sleep_for(10ms);
    }
    EXPECT_GE(pose_sub_->matchedCount(), 1) << "collector never matched the replay\n" << node.output();
    auto gate =
        participant_->createSubscriber<PoseMsg>("pose", tp::QosProfile::kSensor, [](const PoseMsg&) {});
    EXPECT_TRUE(gate) << gate.error();
    if (gate) gate_ = std::move(gate.value());
  }

  bool waitForSamples(std::size_t n, std::chrono::milliseconds timeout) {
    const auto give_up = std::chrono::steady_clock::now() + timeout;
    while (received_.size() < n && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(10ms);
    return received_.size() >= n;
  }

  const int domain_;
  const std::string name_;
  std::filesystem::path dir_;
  std::unique_ptr<tp::Participant> participant_;
  std::unique_ptr<tp::Publisher<msgs::nav_msgs::Odometry>> truth_pub_;
  std::unique_ptr<tp::Subscriber<PoseMsg>> pose_sub_;
  std::unique_ptr<tp::Subscriber<PoseMsg>> gate_;
  Collector received_;
};

}  // namespace dtrrt::localization
