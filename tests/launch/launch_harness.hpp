#pragma once
// Runs dtrrt_launch as a real process in a scratch directory and cleans up after it whatever happens:
// the test process is a child subreaper, so every process the launcher leaves behind becomes its child and
// is found, killed and reaped in TearDown.
#include <gtest/gtest.h>
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dtrrt/proc/child_process.hpp"

namespace dtrrt::launch::testing {

class LaunchTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  // Writes a file into the scratch directory (mode 0755 when executable) and returns its path.
  std::filesystem::path writeFile(const std::string& name, const std::string& text, bool executable = false);

  // Starts the launcher in its own process group; its output is added to what earlier runs printed.
  void start(const std::vector<std::string>& args);
  // Waits for the launcher to exit; on timeout kills it, records a failure and returns -1.
  int wait(std::chrono::milliseconds timeout = std::chrono::seconds(15));
  int run(const std::vector<std::string>& args) {
    start(args);
    return wait();
  }
  // Waits until the output contains `text`; false on timeout or when the launcher exited without it.
  bool waitForOutput(const std::string& text, std::chrono::milliseconds timeout = std::chrono::seconds(10));
  std::string output() const;
  std::vector<std::string> outputLines() const;

  // Pids that nodes wrote into a file in the scratch directory, one a line.
  std::vector<pid_t> readPids(const std::string& name) const;
  // Processes, other than zombies, whose parent is this test process (orphans end up here).
  std::vector<pid_t> liveChildren() const;

  // The launcher's pid, which leads its process group (-1 when none runs).
  pid_t launcherPid() const { return launcher_ ? launcher_->pid() : -1; }

  std::filesystem::path dir_;
  std::unique_ptr<proc::ChildProcess> launcher_;
  std::string earlierOutput_;
};

// True when the process exists and is not a zombie.
bool processRunning(pid_t pid);

// Waits until none of the pids runs; true when they are all gone in time.
bool waitGone(const std::vector<pid_t>& pids, std::chrono::milliseconds timeout = std::chrono::seconds(3));

}  // namespace dtrrt::launch::testing
