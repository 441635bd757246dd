// Writing and reading localization logs (length-delimited Protobuf, see proto/pose_log.proto).
#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "dtrrt/localization/pose_sample.hpp"

namespace dtrrt::localization {

inline constexpr const char* kLogMagic = "dtrrt-pose-log";
inline constexpr std::uint32_t kLogVersion = 1;

enum class LogStatus {
  kOk,
  kCannotOpen,
  kNotALog,  // empty file, or the first record is not our header
  kBadVersion,
  kTruncated,  // the file ends inside a record: the samples before it are kept
  kCorrupt,    // a record does not parse, or holds a sample that is not finite: samples before it are kept
  kWriteFailed,
};

const char* toString(LogStatus status);

struct LogReadResult {
  LogStatus status = LogStatus::kOk;
  std::string error;                // empty when status is kOk; names the record and what was wrong
  std::string source;               // from the header
  std::vector<PoseSample> samples;  // everything readable, in file order
};

// Reads a whole log. Never throws on bad content: a bad tail ends the read with a status and keeps the rest.
LogReadResult readPoseLog(const std::string& path);

// Appends samples to a new log. Each sample is flushed, so a process killed mid-run leaves a readable log
// (at worst with a truncated last record, which the reader reports and drops).
class PoseLogWriter {
 public:
  // Creates (truncates) the file and writes the header; check ok() / error() afterwards.
  PoseLogWriter(const std::string& path, const std::string& source);
  ~PoseLogWriter();
  PoseLogWriter(const PoseLogWriter&) = delete;
  PoseLogWriter& operator=(const PoseLogWriter&) = delete;

  bool ok() const { return status_ == LogStatus::kOk; }
  LogStatus status() const { return status_; }
  const std::string& error() const { return error_; }
  std::size_t written() const { return written_; }

  // Returns false (and records the error) when the write fails; later writes are then refused.
  bool write(const PoseSample& sample);

 private:
  std::ofstream out_;
  LogStatus status_ = LogStatus::kOk;
  std::string error_;
  std::size_t written_ = 0;
};

}  // namespace dtrrt::localization
