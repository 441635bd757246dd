#include "dtrrt/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <system_error>

namespace dtrrt {

namespace {

std::string parentOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Unique within the process (pid) and across threads writing the same target (counter).
std::string temporaryName(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

// A file that is not yet the target: removed unless it was renamed into place.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string name) : name_(std::move(name)) {}
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(name_.c_str());
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::string& name() const { return name_; }

  // Returns the step that failed (errno set), or nullptr.
  const char* create() {
    // O_EXCL: never write through a file or link that someone else put at this name.
    fd_ = ::open(name_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno == EEXIST) {
      // Left by an earlier process that had our pid and was killed mid-write: ours to replace.
      ::unlink(name_.c_str());
      fd_ = ::open(name_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    }
    if (fd_ < 0) {
      // Nothing was created, so there is nothing to unlink; unlinking anyway could remove a file we do not
      // own.
      committed_ = true;
      return "create";
    }
    return nullptr;
  }

  const char* write(std::string_view bytes) {
    while (!bytes.empty()) {
      const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        return "write";
      }
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return nullptr;
  }

  // The replaced file's mode, so that replacing a file does not change who may read it.
  void keepModeOf(const std::string& target) {
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::fchmod(fd_, st.st_mode & 07777);
  }

  // fsync before rename: otherwise a power cut can leave the new name pointing at an empty file.
  const char* syncAndClose() {
    if (::fsync(fd_) != 0) return "fsync";
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) return "close";
    return nullptr;
  }

  const char* renameTo(const std::string& target) {
    if (::rename(name_.c_str(), target.c_str()) != 0) return "rename";
    committed_ = true;
    return nullptr;
  }

 private:
  std::string name_;
  int fd_ = -1;
  bool committed_ = false;
};

// Best effort: the file is complete and in place either way; only the durability of its new name
// across a power cut depends on it, and some file systems refuse fsync on directories.
void syncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

Expected<void> writeFileAtomically(const std::string& path, std::string_view contents) {
  TemporaryFile tmp(temporaryName(path));
  const char* failed = tmp.create();
  if (failed == nullptr) {
    tmp.keepModeOf(path);
    failed = tmp.write(contents);
  }
  if (failed == nullptr) failed = tmp.syncAndClose();
  if (failed == nullptr) failed = tmp.renameTo(path);
  if (failed != nullptr) {
    const int err = errno;
    return Error{"cannot write " + path + ": " + failed + " " + tmp.name() + ": " +
                 std::system_category().message(err)};
  }
  syncDirectory(parentOf(path));
  return {};
}

Expected<void> writeSummaryFile(const std::string& path, const std::string& json) {
  if (path.empty()) return {};
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  return writeFileAtomically(path, json + "\n");
}

}  // namespace dtrrt
