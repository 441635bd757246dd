// Writing and reading localization logs (length-delimited Protobuf, see proto/pose_log.proto).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "dtrrt/localization/pose_sample.hpp"

namespace dtrrt::localization {

inline constexpr const char* kLogMagic = "dtrrt-pose-log";
inline constexpr std::uint32_t kLogVersion = 1;
// No record comes near this (a sample is under 700 bytes): a larger size prefix is damage, not a record.
inline constexpr std::uint32_t kMaxRecordBytes = 64 * 1024;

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
  std::size_t file_bytes = 0;       // the size of what was read
  // The bytes at the end that were not used: from the first bad record to the end (the whole file when no
  // header could be read). 0 when status is kOk.
  std::size_t dropped_bytes = 0;
};

// Reads a whole log. Never throws on bad content: a bad tail ends the read with a status and keeps the rest.
LogReadResult readPoseLog(const std::string& path);
// The same, on the bytes of a log (what readPoseLog does once the file is read; for tests and fuzzers).
LogReadResult parsePoseLog(std::string_view bytes);

// Appends samples to a new log, for a process that may be killed at any moment (kill -9, a power cut):
// - Each record goes to the kernel in one write() as soon as it is written, so a killed process loses none
//   that write() returned for; the most a kill can leave is one torn last record, which the reader drops.
// - A background thread fdatasync()s the file every `sync_period` when something was written, so a power
//   cut loses at most the last period of records. It is a thread because a sync can take tens of
//   milliseconds on a busy disk, and the pose stream must not wait for it.
class PoseLogWriter {
 public:
  static constexpr std::chrono::milliseconds kDefaultSyncPeriod{200};

  // Creates (truncates) the file and writes the header; check ok() / error() afterwards.
  PoseLogWriter(const std::string& path, const std::string& source,
                std::chrono::milliseconds sync_period = kDefaultSyncPeriod);
  // Syncs what was written and closes the file.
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
  bool append(const std::string& record, const std::string& what);
  void fail(LogStatus status, const std::string& what, int err);
  void syncLoop(std::chrono::milliseconds period);

  std::string path_;
  int fd_ = -1;
  LogStatus status_ = LogStatus::kOk;
  std::string error_;
  std::size_t written_ = 0;

  std::mutex sync_mutex_;
  std::condition_variable sync_wake_;
  bool stopping_ = false;           // under sync_mutex_
  bool dirty_ = false;              // under sync_mutex_: written since the last sync
  std::atomic<int> sync_errno_{0};  // set by the sync thread, reported by the next write()
  std::thread syncer_;
};

}  // namespace dtrrt::localization
