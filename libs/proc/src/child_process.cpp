#include "dtrrt/proc/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dtrrt::proc {

using Clock = std::chrono::steady_clock;

std::unique_ptr<ChildProcess> ChildProcess::spawn(const std::vector<std::string>& argv,
                                                  SpawnOptions options) {
  int fds[2];
  if (argv.empty() || pipe(fds) != 0) return nullptr;
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return nullptr;
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    if (options.newProcessGroup) setpgid(0, 0);
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  return std::unique_ptr<ChildProcess>(new ChildProcess(pid, fds[0]));
}

ChildProcess::ChildProcess(pid_t pid, int fd) : pid_(pid), fd_(fd), reader_([this] { drain(); }) {}

ChildProcess::~ChildProcess() {
  {
    std::lock_guard lock(mutex_);
    if (!exit_code_) ::kill(pid_, SIGKILL);
  }
  reap(true);
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  reader_.join();
  close(fd_);
}

void ChildProcess::drain() {
  char buf[4096];
  for (;;) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 100) == 0) {
      // A grandchild may hold the pipe open after the child is gone: stop once told to.
      std::lock_guard lock(mutex_);
      if (stopping_) {
        eof_ = true;
        grew_.notify_all();
        return;
      }
      continue;
    }
    const ssize_t n = read(fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    std::lock_guard lock(mutex_);
    if (n <= 0) {
      eof_ = true;
      grew_.notify_all();
      return;
    }
    // A child that floods its output keeps its first 16 MiB; the rest is dropped, never the test's memory.
    if (output_.size() < (16U << 20)) output_.append(buf, static_cast<std::size_t>(n));
    grew_.notify_all();
  }
}

std::string ChildProcess::output() const {
  std::lock_guard lock(mutex_);
  return output_;
}

void ChildProcess::kill(int signal) {
  std::lock_guard lock(mutex_);
  if (!exit_code_) ::kill(pid_, signal);
}

bool ChildProcess::waitForLine(const std::string& needle, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  std::unique_lock lock(mutex_);
  for (;;) {
    // Only complete lines count, so a needle is never matched half-written (unless the output ended).
    const auto last_nl = output_.rfind('\n');
    const auto hit = output_.find(needle, scanned_);
    if (hit != std::string::npos && ((last_nl != std::string::npos && hit < last_nl) || eof_)) {
      const auto nl = output_.find('\n', hit);
      scanned_ = nl == std::string::npos ? output_.size() : nl + 1;
      return true;
    }
    if (eof_) return false;
    if (grew_.wait_until(lock, end) == std::cv_status::timeout) return false;
  }
}

bool ChildProcess::reap(bool block) {
  {
    std::lock_guard lock(mutex_);
    if (exit_code_) return true;
  }
  int status = 0;
  const pid_t r = waitpid(pid_, &status, block ? 0 : WNOHANG);
  std::lock_guard lock(mutex_);
  if (r < 0 && errno == ECHILD) {
    exit_code_ = -1;  // reaped by someone else (a subreaper's waitpid(-1)): gone, status unknown
    return true;
  }
  if (r != pid_) return false;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

bool ChildProcess::running() {
  return !reap(false);
}

std::optional<int> ChildProcess::waitExit(std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!reap(false)) {
    if (Clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Let the reader take what the child wrote before it exited.
  std::unique_lock lock(mutex_);
  grew_.wait_for(lock, std::chrono::milliseconds(500), [this] { return eof_; });
  return exit_code_;
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  kill(SIGTERM);
  if (auto code = waitExit(grace)) return *code;
  kill(SIGKILL);
  reap(true);
  std::lock_guard lock(mutex_);
  return exit_code_.value_or(-1);
}

}  // namespace dtrrt::proc
