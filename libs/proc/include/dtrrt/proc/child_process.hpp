// A child process with its stdout piped to the test. The destructor kills and reaps it, so a failing test
// never leaves a process behind; the child also dies if the test process dies (PR_SET_PDEATHSIG).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dtrrt::proc {

class ChildProcess {
 public:
  static std::unique_ptr<ChildProcess> spawn(const std::vector<std::string>& argv);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Reads output until a line containing `needle` arrives (true) or the timeout passes / the child exits
  // (false).
  bool waitForLine(const std::string& needle, std::chrono::milliseconds timeout);
  // The exit code, or nullopt if still running after the timeout. A signal death gives 128 + signal.
  std::optional<int> waitExit(std::chrono::milliseconds timeout);
  void kill(int signal);
  pid_t pid() const { return pid_; }
  const std::string& output() const { return output_; }  // everything read so far

 private:
  ChildProcess(pid_t pid, int fd) : pid_(pid), fd_(fd) {}
  bool readSome(std::chrono::milliseconds timeout);  // false on EOF
  bool reap(bool block);

  pid_t pid_;
  int fd_;
  std::string output_;
  std::size_t scanned_ = 0;
  std::optional<int> exit_code_;
};

}  // namespace dtrrt::proc
