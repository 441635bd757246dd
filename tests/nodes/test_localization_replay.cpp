// Multi-process: localization records what it publishes from a ground-truth stream, then replays the log;
// the replayed pose stream must equal the recorded one, with the recorded timing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <thread>

#include "dtrrt/localization/pose_log.hpp"
#include "localization_process_test.hpp"

namespace dtrrt::localization {
namespace {

constexpr int kDomain = 62;                        // this file's DDS domain (node tests use 60-79)
constexpr std::int64_t kToleranceNs = 20'000'000;  // per-sample timing tolerance

class LocalizationReplayTest : public LocalizationProcessTest {
 protected:
  LocalizationReplayTest() : LocalizationProcessTest(kDomain, "loc_replay") {}

  // Records a log of about 3 s and returns its samples.
  std::vector<PoseSample> record(const std::string& log_file) {
    auto node = startNode({"--record", log_file, "--noise-rate-hz", "25", "--noise-latency-s", "0.04",
                           "--noise-sigma-xy", "0.03", "--noise-seed", "7"});
    EXPECT_TRUE(node->waitForLine("ready", 10s)) << node->output();
    // Discovery: the node's ground-truth reader must have matched before the stream starts.
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    while ((truth_pub_->matchedCount() < 1 || pose_sub_->matchedCount() < 1) &&
           std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(20ms);
    }
    std::this_thread::sleep_for(300ms);
    publishGroundTruth(3000ms);
    std::this_thread::sleep_for(200ms);  // let the latency queue drain
    EXPECT_EQ(node->stop(), 0) << node->output();
    const LogReadResult log = readPoseLog(log_file);
    EXPECT_EQ(log.status, LogStatus::kOk) << log.error;
    return log.samples;
  }
};

void expectSamePose(const PoseSample& got, const PoseSample& want, std::size_t i) {
  EXPECT_EQ(got.stamp_ns, want.stamp_ns) << "sample " << i;
  EXPECT_DOUBLE_EQ(got.x, want.x) << "sample " << i;
  EXPECT_DOUBLE_EQ(got.y, want.y) << "sample " << i;
  EXPECT_NEAR(std::remainder(got.theta - want.theta, 2 * M_PI), 0.0, 1e-9) << "sample " << i;
  EXPECT_EQ(got.covariance, want.covariance) << "sample " << i;
  EXPECT_EQ(got.frame_id, want.frame_id) << "sample " << i;
}

// Each replayed sample arrives when the log says: its logged offset from the first, divided by rate, compared
// after removing the median deviation (so one late first sample does not shift all the others). The replay
// follows an absolute schedule, so a machine stall can only make samples late, and the schedule resumes after
// it. Hence: no sample early by more than the tolerance (that would be wrong timing), none late by more than
// kStallNs, and at least 75 % within the tolerance. A wrong rate or no timing at all fails all three.
void expectTiming(const std::vector<PoseSample>& got, const std::vector<PoseSample>& want, double rate) {
  constexpr double kStallNs = 250'000'000;
  ASSERT_EQ(got.size(), want.size());
  ASSERT_FALSE(got.empty());
  std::vector<double> error(got.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const double want_offset = static_cast<double>(want[i].receive_time_ns - want[0].receive_time_ns) / rate;
    error[i] = static_cast<double>(got[i].receive_time_ns - got[0].receive_time_ns) - want_offset;
  }
  std::vector<double> sorted = error;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::size_t on_time = 0;
  std::ostringstream deviations;
  for (const double e : error) {
    const double deviation = e - median;
    deviations << " " << std::lround(deviation * 1e-6);
    if (std::abs(deviation) <= kToleranceNs) ++on_time;
  }
  SCOPED_TRACE("deviations from schedule, ms:" + deviations.str());
  for (std::size_t i = 0; i < error.size(); ++i) {
    EXPECT_GE(error[i] - median, -kToleranceNs) << "sample " << i << " early";
    EXPECT_LE(error[i] - median, kStallNs) << "sample " << i << " late";
  }
  EXPECT_GE(on_time * 4, got.size() * 3) << on_time << " of " << got.size() << " samples within 20 ms";
}

TEST_F(LocalizationReplayTest, RecordedLogReplaysToTheSamePoseStreamWithItsTiming) {
  const std::string log_file = path("poses.log");
  const std::vector<PoseSample> recorded = record(log_file);
  // 25 Hz for 3 s (100 Hz in): the decimation must show, and the log must match what went on the wire. The
  // lower bound is loose because ground truth sent before the node's reader has matched is lost.
  ASSERT_GE(recorded.size(), 40U);
  ASSERT_LE(recorded.size(), 80U);
  const auto live = received_.samples();
  EXPECT_GE(live.size(), recorded.size() * 9 / 10) << "live stream mostly lost?";
  for (std::size_t i = 0; i < live.size() && i < recorded.size(); ++i) {
    if (live[i].stamp_ns == recorded[i].stamp_ns) expectSamePose(live[i], recorded[i], i);
  }

  received_.clear();
  // Replay on the other vendor: the log and the wire contract do not depend on who wrote them.
  auto replay = startReplay({"--replay", log_file, "--dds", "cyclonedds"});
  openGate(*replay);
  ASSERT_TRUE(waitForSamples(recorded.size(), 20s))
      << "got " << received_.size() << " of " << recorded.size() << "\n"
      << replay->output();
  EXPECT_EQ(replay->waitExit(10s).value_or(-1), 0) << replay->output();
  const auto replayed = received_.samples();
  ASSERT_EQ(replayed.size(), recorded.size());
  for (std::size_t i = 0; i < replayed.size(); ++i) expectSamePose(replayed[i], recorded[i], i);
  expectTiming(replayed, recorded, 1.0);
}

TEST_F(LocalizationReplayTest, RateFactorScalesTheReplayTiming) {
  // A log written directly, so this test needs no live run: 40 samples, 50 ms apart with a 300 ms gap.
  const std::string log_file = path("synthetic.log");
  std::vector<PoseSample> samples;
  {
    PoseLogWriter writer(log_file, "test");
    std::int64_t t = 0;
    for (int i = 0; i < 40; ++i) {
      t += (i == 20 ? 300 : 50) * 1'000'000LL;
      PoseSample s;
      s.stamp_ns = 7'000'000'000LL + t;
      s.receive_time_ns = t;
      s.x = i;
      s.y = -i;
      s.theta = 0.1 * i - 1.0;
      s.covariance[0] = 0.5;
      ASSERT_TRUE(writer.write(s));
      samples.push_back(s);
    }
  }
  auto replay = startReplay({"--replay", log_file, "--rate", "2"});
  openGate(*replay);
  ASSERT_TRUE(waitForSamples(samples.size(), 20s)) << received_.size() << "\n" << replay->output();
  EXPECT_EQ(replay->waitExit(10s).value_or(-1), 0) << replay->output();
  const auto replayed = received_.samples();
  ASSERT_EQ(replayed.size(), samples.size());
  for (std::size_t i = 0; i < replayed.size(); ++i) expectSamePose(replayed[i], samples[i], i);
  expectTiming(replayed, samples, 2.0);
}

TEST_F(LocalizationReplayTest, CorruptLogReplaysItsReadablePartAndMissingLogFailsClearly) {
  auto missing = startNode({"--replay", path("nope.log")});
  EXPECT_EQ(missing->waitExit(20s).value_or(-1), 2);
  EXPECT_NE(missing->output().find("cannot replay"), std::string::npos) << missing->output();

  const std::string log_file = path("cut.log");
  {
    PoseLogWriter writer(log_file, "test");
    for (int i = 0; i < 10; ++i) {
      PoseSample s;
      s.stamp_ns = i;
      s.receive_time_ns = i * 10'000'000LL;
      s.x = i;
      ASSERT_TRUE(writer.write(s));
    }
  }
  std::filesystem::resize_file(log_file, std::filesystem::file_size(log_file) - 3);  // cut the last record
  auto replay = startReplay({"--replay", log_file});
  openGate(*replay);
  if (!waitForSamples(9, 20s)) {
    std::ostringstream xs;
    for (const auto& r : received_.samples()) xs << r.x << " ";
    FAIL() << "got " << received_.size() << ": " << xs.str() << "\n" << replay->output();
  }
  EXPECT_EQ(replay->waitExit(10s).value_or(-1), 0) << replay->output();
  EXPECT_NE(replay->output().find("truncated"), std::string::npos) << replay->output();
  EXPECT_EQ(received_.size(), 9U);
}

TEST_F(LocalizationReplayTest, BadParametersExitWithAClearMessage) {
  auto node = startNode({"--noise-sigma-xy", "-1", "--rate", "0"});
  EXPECT_EQ(node->waitExit(20s).value_or(-1), 2);
  EXPECT_NE(node->output().find("sigma_xy"), std::string::npos) << node->output();
  EXPECT_NE(node->output().find("rate"), std::string::npos) << node->output();
}

}  // namespace
}  // namespace dtrrt::localization
