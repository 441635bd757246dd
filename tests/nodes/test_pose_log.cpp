#include <google/protobuf/util/delimited_message_util.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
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
    const LogReadResult r = parsePoseLog(std::string_view(bytes).substr(0, cut));
    if (r.status == LogStatus::kNotALog) {
      EXPECT_TRUE(r.samples.empty());  // cut inside the header
      continue;
    }
    ASSERT_TRUE(r.status == LogStatus::kOk || r.status == LogStatus::kTruncated) << cut << ": " << r.error;
    if (r.status == LogStatus::kTruncated) {
      EXPECT_NE(r.error.find("record"), std::string::npos);
      EXPECT_GT(r.dropped_bytes, 0U);
    }
    EXPECT_GE(r.samples.size(), last_count) << "fewer samples from a longer prefix at " << cut;
    last_count = r.samples.size();
    for (std::size_t i = 0; i < r.samples.size(); ++i) EXPECT_EQ(r.samples[i], sample(static_cast<int>(i)));
  }
  EXPECT_EQ(last_count, 4U);  // one byte short of the whole file: the last record is incomplete
}

// What a kill leaves: the file cut anywhere inside its last record. Every cut keeps all the complete
// records and reports exactly the bytes of the torn one as dropped, naming it.
TEST_F(PoseLogTest, ACutAtEveryByteOfTheLastRecordDropsExactlyThatRecord) {
  constexpr int kSamples = 6;
  writeLog(path("full.log"), kSamples - 1);
  const std::size_t last_start = std::filesystem::file_size(path("full.log"));
  writeLog(path("full.log"), kSamples);
  const std::string bytes = readBytes(path("full.log"));
  ASSERT_GT(bytes.size(), last_start + 300) << "a sample with its covariance is over 300 bytes";
  for (std::size_t cut = last_start; cut <= bytes.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(bytes.size()));
    const LogReadResult r = parsePoseLog(std::string_view(bytes).substr(0, cut));
    EXPECT_EQ(r.file_bytes, cut);
    if (cut == last_start || cut == bytes.size()) {
      EXPECT_EQ(r.status, LogStatus::kOk) << r.error;
      EXPECT_EQ(r.dropped_bytes, 0U);
      EXPECT_EQ(r.samples.size(), cut == last_start ? kSamples - 1U : kSamples * 1U);
      continue;
    }
    EXPECT_EQ(r.status, LogStatus::kTruncated) << r.error;
    EXPECT_EQ(r.dropped_bytes, cut - last_start);
    EXPECT_NE(r.error.find("record " + std::to_string(kSamples) + " at byte " + std::to_string(last_start)),
              std::string::npos)
        << r.error;
    ASSERT_EQ(r.samples.size(), kSamples - 1U);
    for (int i = 0; i < kSamples - 1; ++i) EXPECT_EQ(r.samples[i], sample(i));
  }
}

TEST_F(PoseLogTest, ReadingAFileAndParsingItsBytesAgree) {
  writeLog(path("a.log"), 7);
  const std::string bytes = readBytes(path("a.log"));
  writeBytes(path("cut.log"), bytes.substr(0, bytes.size() - 10));
  const LogReadResult from_file = readPoseLog(path("cut.log"));
  const LogReadResult from_bytes = parsePoseLog(std::string_view(bytes).substr(0, bytes.size() - 10));
  EXPECT_EQ(from_file.status, from_bytes.status);
  EXPECT_EQ(from_file.error, from_bytes.error);
  EXPECT_EQ(from_file.samples, from_bytes.samples);
  EXPECT_EQ(from_file.dropped_bytes, from_bytes.dropped_bytes);
  EXPECT_EQ(from_file.file_bytes, bytes.size() - 10);
}

TEST_F(PoseLogTest, AnImpossibleRecordSizeIsCorruptNotAWaitForMoreBytes) {
  writeLog(path("a.log"), 3);
  std::string bytes = readBytes(path("a.log"));
  const std::size_t bad_at = bytes.size();
  bytes += "\xff\xff\xff\xff\x0f";  // a size prefix of 4 GiB - 1
  bytes += std::string(100, 'x');
  const LogReadResult r = parsePoseLog(bytes);
  EXPECT_EQ(r.status, LogStatus::kCorrupt);
  EXPECT_NE(r.error.find("exceeds"), std::string::npos) << r.error;
  EXPECT_EQ(r.dropped_bytes, bytes.size() - bad_at);
  EXPECT_EQ(r.samples.size(), 3U);
}

TEST_F(PoseLogTest, ANotALogDropsTheWholeFile) {
  const LogReadResult r = parsePoseLog("image: map.pgm\n");
  EXPECT_EQ(r.status, LogStatus::kNotALog);
  EXPECT_EQ(r.dropped_bytes, r.file_bytes);
  writeLog(path("a.log"), 0);
  const std::string header = readBytes(path("a.log"));
  const LogReadResult torn = parsePoseLog(std::string_view(header).substr(0, header.size() - 1));
  EXPECT_EQ(torn.status, LogStatus::kNotALog);
  EXPECT_NE(torn.error.find("inside the header"), std::string::npos) << torn.error;
}

// Each record reaches the kernel as it is written, not when the writer goes: what a kill -9 cannot take away.
TEST_F(PoseLogTest, EveryWrittenRecordIsInTheFileWhileTheWriterIsOpen) {
  PoseLogWriter writer(path("open.log"), "unit test");
  ASSERT_TRUE(writer.ok()) << writer.error();
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(writer.write(sample(i)));
    const LogReadResult r = readPoseLog(path("open.log"));
    ASSERT_EQ(r.status, LogStatus::kOk) << r.error;
    EXPECT_EQ(r.samples.size(), i + 1U);
  }
}

// Logs recorded before the writer framed records itself were written by protobuf's delimited writer.
TEST_F(PoseLogTest, ALogFramedByProtobufsDelimitedWriterReads) {
  {
    std::ofstream out(path("old.log"), std::ios::binary);
    log::PoseLogHeader header;
    header.set_magic(kLogMagic);
    header.set_version(kLogVersion);
    header.set_source("old writer");
    ASSERT_TRUE(google::protobuf::util::SerializeDelimitedToOstream(header, &out));
    for (int i = 0; i < 3; ++i) {
      log::PoseSample m;
      m.set_receive_time_ns(i);
      m.set_x(i);
      m.set_frame_id("map");
      ASSERT_TRUE(google::protobuf::util::SerializeDelimitedToOstream(m, &out));
    }
  }
  const LogReadResult r = readPoseLog(path("old.log"));
  ASSERT_EQ(r.status, LogStatus::kOk) << r.error;
  EXPECT_EQ(r.source, "old writer");
  ASSERT_EQ(r.samples.size(), 3U);
  EXPECT_EQ(r.samples[2].x, 2.0);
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
  EXPECT_GT(r.dropped_bytes, bytes.size() / 2);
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

// Found by fuzz/pose_log: a sample with more than 36 covariance entries was copied into the 36-entry array
// before the count was checked, writing past it into the frame id (a SEGV, or a corrupt sample).
TEST_F(PoseLogTest, TooManyCovarianceEntriesAreCorruptNotAnOverflow) {
  std::ostringstream out;
  log::PoseLogHeader header;
  header.set_magic(kLogMagic);
  header.set_version(kLogVersion);
  ASSERT_TRUE(google::protobuf::util::SerializeDelimitedToOstream(header, &out));
  log::PoseSample m;
  m.set_x(1.0);
  m.set_frame_id("map");
  for (int i = 0; i < 1000; ++i) m.add_covariance(1e-3);
  ASSERT_TRUE(google::protobuf::util::SerializeDelimitedToOstream(m, &out));
  const LogReadResult r = parsePoseLog(out.str());
  EXPECT_EQ(r.status, LogStatus::kCorrupt);
  EXPECT_NE(r.error.find("covariance does not have 36 entries"), std::string::npos) << r.error;
  EXPECT_TRUE(r.samples.empty());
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
  EXPECT_NE(writer.error().find("No such file or directory"), std::string::npos) << writer.error();
  EXPECT_FALSE(writer.write(sample(0)));
}

}  // namespace
}  // namespace dtrrt::localization
