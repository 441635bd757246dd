// Writing localization logs so that a kill or a power cut loses as little as possible (see pose_log.hpp).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "dtrrt/localization/pose_log.hpp"
#include "proto/pose_log.pb.h"

namespace dtrrt::localization {

namespace pb = dtrrt::localization::log;

namespace {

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

// The record as google::protobuf::util::SerializeDelimitedToOstream frames it (a varint size, then the
// message), built whole so that it reaches the file in one write().
std::string frame(const google::protobuf::MessageLite& m) {
  const std::string body = m.SerializeAsString();
  std::string record;
  auto size = static_cast<std::uint32_t>(body.size());
  for (; size >= 0x80; size >>= 7) record.push_back(static_cast<char>((size & 0x7F) | 0x80));
  record.push_back(static_cast<char>(size));
  return record + body;
}

std::string parentOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

PoseLogWriter::PoseLogWriter(const std::string& path, const std::string& source,
                             std::chrono::milliseconds sync_period)
    : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    fail(LogStatus::kCannotOpen, "cannot create " + path, errno);
    return;
  }
  pb::PoseLogHeader header;
  header.set_magic(kLogMagic);
  header.set_version(kLogVersion);
  header.set_source(source);
  header.set_created_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count());
  if (!append(frame(header), "the header")) return;
  // The header and the file's name on disk now, so that after a power cut there is a log to read at all.
  if (::fdatasync(fd_) != 0) {
    fail(LogStatus::kWriteFailed, "cannot sync " + path, errno);
    return;
  }
  if (const int dir = ::open(parentOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);  // best effort: some file systems refuse fsync on a directory
    ::close(dir);
  }
  syncer_ = std::thread([this, sync_period] { syncLoop(sync_period); });
}

PoseLogWriter::~PoseLogWriter() {
  if (syncer_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(sync_mutex_);
      stopping_ = true;
    }
    sync_wake_.notify_one();
    syncer_.join();
  }
  if (fd_ >= 0) {
    ::fdatasync(fd_);
    ::close(fd_);
  }
}

void PoseLogWriter::fail(LogStatus status, const std::string& what, int err) {
  status_ = status;
  error_ = what + ": " + std::system_category().message(err);
}

bool PoseLogWriter::append(const std::string& record, const std::string& what) {
  std::string_view rest = record;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd_, rest.data(), rest.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      fail(LogStatus::kWriteFailed, "cannot write " + what + " to " + path_, errno);
      return false;
    }
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

bool PoseLogWriter::write(const PoseSample& sample) {
  if (status_ != LogStatus::kOk) {
    return false;
  }
  if (const int err = sync_errno_.load(); err != 0) {
    // The kernel may have dropped written pages (EIO): what is on disk can no longer be vouched for.
    fail(LogStatus::kWriteFailed, "cannot sync " + path_, err);
    return false;
  }
  if (!append(frame(toProto(sample)), "sample " + std::to_string(written_ + 1))) {
    return false;
  }
  ++written_;
  {
    std::lock_guard<std::mutex> lock(sync_mutex_);
    dirty_ = true;
  }
  return true;
}

void PoseLogWriter::syncLoop(std::chrono::milliseconds period) {
  std::unique_lock<std::mutex> lock(sync_mutex_);
  while (!stopping_) {
    sync_wake_.wait_for(lock, period, [this] { return stopping_; });
    if (!dirty_) continue;
    dirty_ = false;
    lock.unlock();
    if (::fdatasync(fd_) != 0) sync_errno_ = errno;
    lock.lock();
  }
}

}  // namespace dtrrt::localization
