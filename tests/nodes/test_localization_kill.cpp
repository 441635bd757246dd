// Multi-process: localization is killed with SIGKILL while it records. The log must hold every pose it
// published up to a moment before the kill, and a replay of it must publish them all and say how many bytes
// at the end it dropped and why.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <thread>

#include "dtrrt/localization/pose_log.hpp"
#include "localization_process_test.hpp"

namespace dtrrt::localization {
namespace {

constexpr int kDomain = 71;  // this file's DDS domain (node tests use 60-79)
// Every pose published this long before the kill must be in the log. The writer puts each record in the
// kernel as it publishes, so only the pose in flight at the kill may be missing; 100 ms is 2.5 periods at
// 25 Hz, room for a loaded machine.
constexpr std::int64_t kMaxLossNs = 100'000'000;

class LocalizationKillTest : public LocalizationProcessTest {
 protected:
  LocalizationKillTest() : LocalizationProcessTest(kDomain, "loc_kill") {}
};

std::string readBytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One framed sample record, as the writer puts it in a log.
std::string oneRecord(const std::string& scratch) {
  PoseSample s;
  s.receive_time_ns = std::numeric_limits<std::int64_t>::max() / 2;
  s.covariance[0] = 0.01;
  std::size_t header = 0;
  {
    PoseLogWriter writer(scratch, "scratch");
    header = std::filesystem::file_size(scratch);
    EXPECT_TRUE(writer.write(s));
  }
  return readBytes(scratch).substr(header);
}

TEST_F(LocalizationKillTest, KilledWhileRecordingTheLogKeepsEveryPoseAndReplaySaysWhatItDropped) {
  const std::string log_file = path("killed.log");
  // Live poses on a topic of their own: the killed writer is not unmatched until its lease runs out, and it
  // must not be taken for the replay's writer below.
  Collector live;
  auto live_sub = participant_->createSubscriber<PoseMsg>("pose_live", tp::QosProfile::kSensor,
                                                          [&live](const PoseMsg& m) { live.add(m); });
  ASSERT_TRUE(live_sub) << live_sub.error();
  auto node = startNode({"--record", log_file, "--topics-pose", "pose_live", "--noise-rate-hz", "25",
                         "--noise-latency-s", "0.04", "--noise-sigma-xy", "0.03", "--noise-seed", "11"});
  ASSERT_TRUE(node->waitForLine("ready", 10s)) << node->output();
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while ((truth_pub_->matchedCount() < 1 || live_sub.value()->matchedCount() < 1) &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);

  // Kill it mid-stream: ground truth keeps coming for a while after the kill.
  std::thread truth([this] { publishGroundTruth(3000ms); });
  std::this_thread::sleep_for(2000ms);
  const std::int64_t kill_ns = runtime::steadyNowNs();
  node->kill(SIGKILL);
  truth.join();
  ASSERT_EQ(node->waitExit(10s).value_or(-1), 128 + SIGKILL) << node->output();

  const LogReadResult log = readPoseLog(log_file);
  // One write() per record: a kill leaves at most a torn last record, and in practice none.
  ASSERT_TRUE(log.status == LogStatus::kOk || log.status == LogStatus::kTruncated) << log.error;
  EXPECT_LT(log.dropped_bytes, 700U) << log.error;
  ASSERT_GE(log.samples.size(), 30U) << "2 s at 25 Hz";
  const std::int64_t last_ns = log.samples.back().receive_time_ns;
  std::cout << "killed log: " << log.samples.size() << " samples, " << log.file_bytes << " bytes, "
            << log.dropped_bytes << " dropped; the last recorded pose " << (kill_ns - last_ns) / 1'000'000
            << " ms before the kill\n";
  // What went on the wire is what was recorded: each pose received up to 100 ms before the kill is in the
  // log. (Not "the log reaches to 100 ms before the kill": on a loaded machine the node may simply have been
  // given no CPU to publish in its last 100 ms; CI saw 121 ms beside a container test.)
  std::int64_t newestChecked = 0;
  std::size_t checked = 0;
  for (const PoseSample& got : live.samples()) {
    if (got.receive_time_ns >= kill_ns - kMaxLossNs) continue;
    ++checked;
    newestChecked = std::max(newestChecked, got.receive_time_ns);
    const auto it = std::find_if(log.samples.begin(), log.samples.end(),
                                 [&](const PoseSample& s) { return s.stamp_ns == got.stamp_ns; });
    ASSERT_NE(it, log.samples.end()) << "a pose received " << (kill_ns - got.receive_time_ns) / 1'000'000
                                     << " ms before the kill is not in the log";
    EXPECT_DOUBLE_EQ(it->x, got.x);
    EXPECT_DOUBLE_EQ(it->y, got.y);
  }
  EXPECT_GE(checked, log.samples.size() * 8 / 10) << "live stream mostly lost?";
  EXPECT_GE(last_ns, newestChecked - kMaxLossNs) << "the log ends before the last pose seen on the wire";

  // Tear the tail as a kill inside a write (or a power cut) would, then replay: the complete records play
  // and the torn bytes are reported.
  const std::string torn = oneRecord(path("scratch.log")).substr(0, 100);
  std::ofstream(log_file, std::ios::binary | std::ios::app) << torn;
  const std::size_t dropped = log.dropped_bytes + torn.size();
  const std::size_t file_bytes = log.file_bytes + torn.size();
  auto replay = startReplay({"--replay", log_file});
  openGate(*replay);
  ASSERT_TRUE(waitForSamples(log.samples.size(), 20s))
      << "got " << received_.size() << " of " << log.samples.size() << "\n"
      << replay->output();
  EXPECT_EQ(replay->waitExit(10s).value_or(-1), 0) << replay->output();
  const std::string out = replay->output();
  EXPECT_NE(out.find("dropped the last " + std::to_string(dropped) + " of " + std::to_string(file_bytes) +
                     " bytes: log is truncated: record " + std::to_string(log.samples.size() + 1)),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("file ends inside the record"), std::string::npos) << out;
  EXPECT_NE(out.find(std::to_string(dropped) + " bytes dropped at the end) on"), std::string::npos) << out;
  EXPECT_NE(out.find("replay done: " + std::to_string(log.samples.size()) + " of " +
                     std::to_string(log.samples.size()) + " samples published, " + std::to_string(dropped) +
                     " bytes dropped"),
            std::string::npos)
      << out;
  const auto replayed = received_.samples();
  ASSERT_EQ(replayed.size(), log.samples.size());
  for (std::size_t i = 0; i < replayed.size(); ++i) {
    EXPECT_EQ(replayed[i].stamp_ns, log.samples[i].stamp_ns) << "sample " << i;
    EXPECT_DOUBLE_EQ(replayed[i].x, log.samples[i].x) << "sample " << i;
  }
}

}  // namespace
}  // namespace dtrrt::localization
