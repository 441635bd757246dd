#include "dtrrt/localization/pose_log.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>

#include <chrono>
#include <cmath>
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

pb::PoseSample toProto(const PoseSample& s) {
  pb::PoseSample m;
  m.set_stamp_ns(s.stamp_ns);
  m.set_receive_time_ns(s.receive_time_ns);
  m.set_x(s.x);
  m.set_y(s.y);
  m.set_theta(s.theta);
  for (const double c : s.covariance) {
    m.add_covariance(c);
  }
  m.set_frame_id(s.frame_id);
  return m;
}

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
  for (int i = 0; i < m.covariance_size(); ++i) {
    s.covariance[static_cast<std::size_t>(i)] = m.covariance(i);
  }
  s.frame_id = m.frame_id();
  return s;
}

// After a failed parse at `offset`: does the file end inside this record (truncated) or not (corrupt)?
LogStatus diagnose(const std::string& bytes, std::size_t offset) {
  google::protobuf::io::CodedInputStream in(reinterpret_cast<const std::uint8_t*>(bytes.data()) + offset,
                                            static_cast<int>(bytes.size() - offset));
  std::uint32_t size = 0;
  if (!in.ReadVarint32(&size)) {
    return LogStatus::kTruncated;  // the size prefix itself is cut off
  }
  const auto body_start = offset + static_cast<std::size_t>(in.CurrentPosition());
  return body_start + size > bytes.size() ? LogStatus::kTruncated : LogStatus::kCorrupt;
}

std::string recordError(std::size_t record, std::size_t offset, const std::string& what) {
  std::ostringstream os;
  os << "record " << record << " at byte " << offset << ": " << what;
  return os.str();
}

void readHeader(google::protobuf::io::ArrayInputStream& in, LogReadResult& result) {
  pb::PoseLogHeader header;
  bool clean_eof = false;
  if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&header, &in, &clean_eof) ||
      header.magic() != kLogMagic) {
    result.status = LogStatus::kNotALog;
    result.error = clean_eof ? "file is empty" : "first record is not a dtrrt-pose-log header";
    return;
  }
  if (header.version() != kLogVersion) {
    result.status = LogStatus::kBadVersion;
    result.error =
        "log version " + std::to_string(header.version()) + ", expected " + std::to_string(kLogVersion);
    return;
  }
  result.source = header.source();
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

LogReadResult readPoseLog(const std::string& path) {
  LogReadResult result;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    result.status = LogStatus::kCannotOpen;
    result.error = "cannot open " + path;
    return result;
  }
  // Logs are small (about 100 bytes a sample), and holding the bytes lets a failure be diagnosed exactly.
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  google::protobuf::io::ArrayInputStream in(bytes.data(), static_cast<int>(bytes.size()));
  readHeader(in, result);
  if (result.status != LogStatus::kOk) {
    return result;
  }
  for (std::size_t record = 1;; ++record) {
    const auto offset = static_cast<std::size_t>(in.ByteCount());
    pb::PoseSample m;
    bool clean_eof = false;
    if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&m, &in, &clean_eof)) {
      if (clean_eof) {
        return result;
      }
      result.status = diagnose(bytes, offset);
      result.error = recordError(
          record, offset,
          result.status == LogStatus::kTruncated ? "file ends inside the record" : "record does not parse");
      return result;
    }
    std::string what = checkRecord(m);
    PoseSample sample = fromProto(m);
    if (what.empty() && !isFinite(sample)) {
      what = "non-finite pose or covariance";
    }
    if (what.empty() && !result.samples.empty() &&
        sample.receive_time_ns < result.samples.back().receive_time_ns) {
      what = "receive time goes backwards";
    }
    if (!what.empty()) {
      result.status = LogStatus::kCorrupt;
      result.error = recordError(record, offset, what);
      return result;
    }
    result.samples.push_back(std::move(sample));
  }
}

PoseLogWriter::PoseLogWriter(const std::string& path, const std::string& source)
    : out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) {
    status_ = LogStatus::kCannotOpen;
    error_ = "cannot create " + path;
    return;
  }
  pb::PoseLogHeader header;
  header.set_magic(kLogMagic);
  header.set_version(kLogVersion);
  header.set_source(source);
  header.set_created_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count());
  if (!google::protobuf::util::SerializeDelimitedToOstream(header, &out_) || !out_.flush()) {
    status_ = LogStatus::kWriteFailed;
    error_ = "cannot write the header to " + path;
  }
}

PoseLogWriter::~PoseLogWriter() = default;

bool PoseLogWriter::write(const PoseSample& sample) {
  if (status_ != LogStatus::kOk) {
    return false;
  }
  if (!google::protobuf::util::SerializeDelimitedToOstream(toProto(sample), &out_) || !out_.flush()) {
    status_ = LogStatus::kWriteFailed;
    error_ = "write of sample " + std::to_string(written_ + 1) + " failed";
    return false;
  }
  ++written_;
  return true;
}

}  // namespace dtrrt::localization
