#include "dtrrt/proc/child_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <thread>

namespace dtrrt::proc {

using Clock = std::chrono::steady_clock;

std::unique_ptr<ChildProcess> ChildProcess::spawn(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe(fds) != 0) return nullptr;
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return nullptr;
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    dup2(fds[1], STDOUT_FILENO);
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

ChildProcess::~ChildProcess() {
  if (!exit_code_) {
    ::kill(pid_, SIGKILL);
    reap(true);
  }
  close(fd_);
}

void ChildProcess::kill(int signal) {
  if (!exit_code_) ::kill(pid_, signal);
}

bool ChildProcess::readSome(std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  if (poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return true;
  char buf[4096];
  const ssize_t n = read(fd_, buf, sizeof buf);
  if (n <= 0) return false;
  output_.append(buf, static_cast<std::size_t>(n));
  return true;
}

bool ChildProcess::waitForLine(const std::string& needle, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    // Only complete lines count, so a needle is never matched half-written.
    const auto last_nl = output_.rfind('\n');
    if (last_nl != std::string::npos && last_nl + 1 > scanned_) {
      const auto hit = output_.find(needle, scanned_);
      if (hit != std::string::npos && hit < last_nl) {
        scanned_ = output_.find('\n', hit) + 1;
        return true;
      }
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0) return false;
    if (!readSome(std::min(left, std::chrono::milliseconds(100)))) {
      // EOF: one last scan of what is there.
      const auto hit = output_.find(needle, scanned_);
      return hit != std::string::npos;
    }
  }
}

bool ChildProcess::reap(bool block) {
  int status = 0;
  const pid_t r = waitpid(pid_, &status, block ? 0 : WNOHANG);
  if (r != pid_) return false;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return true;
}

std::optional<int> ChildProcess::waitExit(std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!exit_code_) {
    if (reap(false)) break;
    if (Clock::now() >= end) return std::nullopt;
    if (!readSome(std::chrono::milliseconds(20))) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  while (readSome(std::chrono::milliseconds(0)) && output_.size() < (1U << 20)) {
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0) break;
  }
  return exit_code_;
}

}  // namespace dtrrt::proc
