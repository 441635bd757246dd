// Reading localization logs (the writer is in pose_log_writer.cpp).
#include "dtrrt/localization/pose_log.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "proto/pose_log.pb.h"

namespace dtrrt::localization {

namespace pb = dtrrt::localization::log;

const char* toString(LogStatus status) {
  switch (status) {
    case LogStatus::kOk:
      return "ok";
    case LogStatus::kCannotOpen:
      return "cannot open file";
    case LogStatus::kNotALog:
      return "not a pose log";
    case LogStatus::kBadVersion:
      return "unsupported log version";
    case LogStatus::kTruncated:
      return "log is truncated";
    case LogStatus::kCorrupt:
      return "log is corrupt";
    case LogStatus::kWriteFailed:
      return "write failed";
  }
  return "unknown log status";
}

namespace {

constexpr std::size_t kMaxFrameIdLength = 256;

// Returns an empty string when the record is a valid sample, else what is wrong with it. Proto3 parsing is
// lenient (garbage often parses as unknown fields), so the content is checked too.
std::string checkRecord(const pb::PoseSample& m) {
  if (!m.GetReflection()->GetUnknownFields(m).empty()) {
    return "unknown fields";
  }
  if (m.covariance_size() != 0 && m.covariance_size() != 36) {
    return "covariance does not have 36 entries";
  }
  if (m.frame_id().size() > kMaxFrameIdLength) {
    return "frame_id too long";
  }
  return {};
}

PoseSample fromProto(const pb::PoseSample& m) {
  PoseSample s;
  s.stamp_ns = m.stamp_ns();
  s.receive_time_ns = m.receive_time_ns();
  s.x = m.x();
  s.y = m.y();
  s.theta = m.theta();
  // Bounded by the array, not by the record: a record is converted before checkRecord refuses a wrong count.
  for (int i = 0; i < m.covariance_size() && static_cast<std::size_t>(i) < s.covariance.size(); ++i) {
    s.covariance[static_cast<std::size_t>(i)] = m.covariance(i);
  }
  s.frame_id = m.frame_id();
  return s;
}

std::string recordError(std::size_t record, std::size_t offset, const std::string& what) {
  std::ostringstream os;
  os << "record " << record << " at byte " << offset << ": " << what;
  return os.str();
}

// One length-delimited record: a varint size, then that many bytes.
struct Frame {
  enum class Kind { kRecord, kEnd, kTruncated, kCorrupt } kind = Kind::kEnd;
  std::string_view body;
  std::size_t next = 0;  // offset of the record after this one
  std::string what;      // for kTruncated and kCorrupt
};

Frame nextFrame(std::string_view bytes, std::size_t offset) {
  Frame f;
  if (offset == bytes.size()) return f;
  std::uint64_t size = 0;
  std::size_t pos = offset;
  for (int shift = 0;; shift += 7) {
    if (pos == bytes.size()) {
      f.kind = Frame::Kind::kTruncated;
      f.what = "file ends inside the record's size prefix";
      return f;
    }
    const auto byte = static_cast<std::uint8_t>(bytes[pos++]);
    size |= static_cast<std::uint64_t>(byte & 0x7F) << shift;
    if ((byte & 0x80) == 0) break;
    if (shift >= 28) {  // a uint32 varint has at most 5 bytes
      f.kind = Frame::Kind::kCorrupt;
      f.what = "malformed size prefix";
      return f;
    }
  }
  if (size > kMaxRecordBytes) {
    f.kind = Frame::Kind::kCorrupt;
    f.what = "declared size " + std::to_string(size) + " exceeds " + std::to_string(kMaxRecordBytes);
    return f;
  }
  if (size > bytes.size() - pos) {
    f.kind = Frame::Kind::kTruncated;
    f.what = "file ends inside the record (" + std::to_string(bytes.size() - pos) + " of " +
             std::to_string(size) + " bytes)";
    return f;
  }
  f.kind = Frame::Kind::kRecord;
  f.body = bytes.substr(pos, size);
  f.next = pos + size;
  return f;
}

// Reads the header at the start; returns the offset of the first sample, or 0 when the result says why not.
std::size_t readHeader(std::string_view bytes, LogReadResult& result) {
  const Frame f = nextFrame(bytes, 0);
  pb::PoseLogHeader header;
  if (f.kind != Frame::Kind::kRecord ||
      !header.ParseFromArray(f.body.data(), static_cast<int>(f.body.size())) || header.magic() != kLogMagic) {
    result.status = LogStatus::kNotALog;
    result.error = bytes.empty()                       ? "file is empty"
                   : f.kind == Frame::Kind::kTruncated ? "file ends inside the header"
                                                       : "first record is not a dtrrt-pose-log header";
    return 0;
  }
  if (header.version() != kLogVersion) {
    result.status = LogStatus::kBadVersion;
    result.error =
        "log version " + std::to_string(header.version()) + ", expected " + std::to_string(kLogVersion);
    return 0;
  }
  result.source = header.source();
  return f.next;
}

// Empty when the record is a good next sample, else what is wrong with it.
std::string checkSample(const pb::PoseSample& m, const PoseSample& sample, const LogReadResult& result) {
  std::string what = checkRecord(m);
  if (what.empty() && !isFinite(sample)) what = "non-finite pose or covariance";
  if (what.empty() && !result.samples.empty() &&
      sample.receive_time_ns < result.samples.back().receive_time_ns)
    what = "receive time goes backwards";
  return what;
}

}  // namespace

bool isFinite(const PoseSample& s) {
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta)) {
    return false;
  }
  for (const double c : s.covariance) {
    if (!std::isfinite(c)) {
      return false;
    }
  }
  return true;
}

LogReadResult parsePoseLog(std::string_view bytes) {
  LogReadResult result;
  result.file_bytes = bytes.size();
  result.dropped_bytes = bytes.size();
  std::size_t offset = readHeader(bytes, result);
  if (result.status != LogStatus::kOk) return result;
  for (std::size_t record = 1;; ++record) {
    result.dropped_bytes = bytes.size() - offset;
    const Frame f = nextFrame(bytes, offset);
    if (f.kind == Frame::Kind::kEnd) return result;
    if (f.kind != Frame::Kind::kRecord) {
      result.status = f.kind == Frame::Kind::kTruncated ? LogStatus::kTruncated : LogStatus::kCorrupt;
      result.error = recordError(record, offset, f.what);
      return result;
    }
    pb::PoseSample m;
    PoseSample sample;
    std::string what = "record does not parse";
    if (m.ParseFromArray(f.body.data(), static_cast<int>(f.body.size()))) {
      sample = fromProto(m);
      what = checkSample(m, sample, result);
    }
    if (!what.empty()) {
      result.status = LogStatus::kCorrupt;
      result.error = recordError(record, offset, what);
      return result;
    }
    result.samples.push_back(std::move(sample));
    offset = f.next;
  }
}

LogReadResult readPoseLog(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    LogReadResult result;
    result.status = LogStatus::kCannotOpen;
    result.error = "cannot open " + path;
    return result;
  }
  // Logs are small (about 350 bytes a sample), and holding the bytes lets a failure be diagnosed exactly.
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  return parsePoseLog(bytes);
}

}  // namespace dtrrt::localization
