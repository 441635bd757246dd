// A child process with its stdout and stderr piped to the test. A thread drains the pipe all the time, so a
// child that logs a lot never blocks on a full pipe while the test waits for something else. The destructor
// kills and reaps it, so a failing test never leaves a process behind; the child also dies if the test
// process dies (PR_SET_PDEATHSIG).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace dtrrt::proc {

struct SpawnOptions {
  bool newProcessGroup = false;  // the child leads its own group (kill(-pid, sig) reaches what it starts)
};

class ChildProcess {
 public:
  /// nullptr when the process cannot be started.
  static std::unique_ptr<ChildProcess> spawn(const std::vector<std::string>& argv, SpawnOptions options = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Waits until a line containing `needle` arrives after the last one matched (true) or the timeout passes /
  // the child's output ends (false).
  bool waitForLine(const std::string& needle, std::chrono::milliseconds timeout);
  // The exit code, or nullopt if still running after the timeout. A signal death gives 128 + signal.
  std::optional<int> waitExit(std::chrono::milliseconds timeout);
  bool running();
  // SIGTERM, up to `grace` to exit, then SIGKILL. The exit code (128 + 9 when it had to be killed).
  int stop(std::chrono::milliseconds grace = std::chrono::seconds(5));
  void kill(int signal);
  pid_t pid() const { return pid_; }
  std::string output() const;  // everything read so far

 private:
  ChildProcess(pid_t pid, int fd);
  void drain();
  bool reap(bool block);

  pid_t pid_;
  int fd_;
  mutable std::mutex mutex_;
  std::condition_variable grew_;
  std::string output_;
  bool eof_ = false;
  bool stopping_ = false;
  std::size_t scanned_ = 0;
  std::optional<int> exit_code_;
  std::thread reader_;
};

}  // namespace dtrrt::proc
