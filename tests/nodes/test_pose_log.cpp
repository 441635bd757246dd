#include <google/protobuf/util/delimited_message_util.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "dtrrt/localization/pose_log.hpp"
#include "proto/pose_log.pb.h"

namespace dtrrt::localization {
namespace {

class PoseLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("dtrrt_pose_log_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

PoseSample sample(int i) {
  PoseSample s;
  s.stamp_ns = 1'000'000'000LL + i * 20'000'000LL;
  s.receive_time_ns = 5'000'000'000LL + i * 20'000'000LL + 123;
  s.x = 1.0 + 0.1 * i;
  s.y = -2.0 + 0.05 * i;
  s.theta = std::remainder(0.3 * i, 2 * M_PI);
  s.covariance[0] = 4e-4;
  s.covariance[7] = 4e-4;
  s.covariance[35] = 1e-4;
  s.frame_id = "map";
  return s;
}

void writeLog(const std::string& file, int n) {
  PoseLogWriter writer(file, "unit test");
  ASSERT_TRUE(writer.ok()) << writer.error();
  for (int i = 0; i < n; ++i) ASSERT_TRUE(writer.write(sample(i)));
  EXPECT_EQ(writer.written(), static_cast<std::size_t>(n));
}

std::string readBytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

TEST_F(PoseLogTest, RoundTripKeepsEverySampleExactly) {
  writeLog(path("a.log"), 50);
  const LogReadResult r = readPoseLog(path("a.log"));
  ASSERT_EQ(r.status, LogStatus::kOk) << r.error;
  EXPECT_EQ(r.source, "unit test");
  ASSERT_EQ(r.samples.size(), 50U);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(r.samples[i], sample(i)) << "sample " << i;
}

TEST_F(PoseLogTest, HeaderOnlyLogHasNoSamples) {
  writeLog(path("empty.log"), 0);
  const LogReadResult r = readPoseLog(path("empty.log"));
  EXPECT_EQ(r.status, LogStatus::kOk) << r.error;
  EXPECT_TRUE(r.samples.empty());
}

TEST_F(PoseLogTest, TruncationAtEveryByteKeepsTheCompleteRecords) {
  writeLog(path("full.log"), 5);
  const std::string bytes = readBytes(path("full.log"));
  std::size_t last_count = 0;
  for (std::size_t cut = 1; cut < bytes.size(); ++cut) {
    writeBytes(path("cut.log"), bytes.substr(0, cut));
    const LogReadResult r = readPoseLog(path("cut.log"));
    if (r.status == LogStatus::kNotALog) {
      EXPECT_TRUE(r.samples.empty());  // cut inside the header
      continue;
    }
    ASSERT_TRUE(r.status == LogStatus::kOk || r.status == LogStatus::kTruncated) << cut << ": " << r.error;
    if (r.status == LogStatus::kTruncated) {
      EXPECT_NE(r.error.find("record"), std::string::npos);
    }
    EXPECT_GE(r.samples.size(), last_count) << "fewer samples from a longer prefix at " << cut;
    last_count = r.samples.size();
    for (std::size_t i = 0; i < r.samples.size(); ++i) EXPECT_EQ(r.samples[i], sample(static_cast<int>(i)));
  }
  EXPECT_EQ(last_count, 4U);  // one byte short of the whole file: the last record is incomplete
}

TEST_F(PoseLogTest, GarbageInTheMiddleKeepsTheSamplesBeforeIt) {
  writeLog(path("a.log"), 10);
  std::string bytes = readBytes(path("a.log"));
  // Overwrite the second half with bytes that are not a valid record stream.
  for (std::size_t i = bytes.size() / 2; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xFF);
  writeBytes(path("bad.log"), bytes);
  const LogReadResult r = readPoseLog(path("bad.log"));
  EXPECT_TRUE(r.status == LogStatus::kCorrupt || r.status == LogStatus::kTruncated) << toString(r.status);
  EXPECT_FALSE(r.error.empty());
  EXPECT_GE(r.samples.size(), 3U);
  EXPECT_LT(r.samples.size(), 10U);
  for (std::size_t i = 0; i < r.samples.size(); ++i) EXPECT_EQ(r.samples[i], sample(static_cast<int>(i)));
}

TEST_F(PoseLogTest, NonFiniteSampleIsReportedAsCorrupt) {
  {
    PoseLogWriter writer(path("nan.log"), "unit test");
    writer.write(sample(0));
    PoseSample bad = sample(1);
    bad.x = std::numeric_limits<double>::quiet_NaN();
    writer.write(bad);
    writer.write(sample(2));
  }
  const LogReadResult r = readPoseLog(path("nan.log"));
  EXPECT_EQ(r.status, LogStatus::kCorrupt);
  EXPECT_NE(r.error.find("record 2"), std::string::npos) << r.error;
  EXPECT_EQ(r.samples.size(), 1U);
}

TEST_F(PoseLogTest, ReceiveTimeGoingBackwardsIsCorrupt) {
  {
    PoseLogWriter writer(path("back.log"), "unit test");
    writer.write(sample(3));
    writer.write(sample(1));
  }
  const LogReadResult r = readPoseLog(path("back.log"));
  EXPECT_EQ(r.status, LogStatus::kCorrupt);
  EXPECT_NE(r.error.find("backwards"), std::string::npos) << r.error;
  EXPECT_EQ(r.samples.size(), 1U);
}

TEST_F(PoseLogTest, FilesThatAreNotLogsAreRejected) {
  writeBytes(path("zero.log"), "");
  EXPECT_EQ(readPoseLog(path("zero.log")).status, LogStatus::kNotALog);
  writeBytes(path("text.log"), "image: map.pgm\nresolution: 0.05\n");
  EXPECT_EQ(readPoseLog(path("text.log")).status, LogStatus::kNotALog);
  EXPECT_EQ(readPoseLog(path("missing.log")).status, LogStatus::kCannotOpen);
}

TEST_F(PoseLogTest, OtherVersionIsRejected) {
  log::PoseLogHeader header;
  header.set_magic(kLogMagic);
  header.set_version(kLogVersion + 1);
  {
    std::ofstream out(path("v2.log"), std::ios::binary);
    ASSERT_TRUE(google::protobuf::util::SerializeDelimitedToOstream(header, &out));
  }
  const LogReadResult r = readPoseLog(path("v2.log"));
  EXPECT_EQ(r.status, LogStatus::kBadVersion);
  EXPECT_NE(r.error.find("version"), std::string::npos);
}

TEST_F(PoseLogTest, WriterReportsAnUncreatableFile) {
  PoseLogWriter writer(path("no/such/dir/x.log"), "unit test");
  EXPECT_FALSE(writer.ok());
  EXPECT_EQ(writer.status(), LogStatus::kCannotOpen);
  EXPECT_FALSE(writer.write(sample(0)));
}

}  // namespace
}  // namespace dtrrt::localization
