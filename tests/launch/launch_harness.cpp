#include "launch_harness.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

namespace dtrrt::launch::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Fields of /proc/<pid>/stat after the command name: state, then ppid.
bool readStat(pid_t pid, char& state, pid_t& ppid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream rest(text.substr(close + 1));
  return static_cast<bool>(rest >> state >> ppid);
}

void reapAll() {
  while (::waitpid(-1, nullptr, WNOHANG) > 0) {
  }
}

}  // namespace

bool processRunning(pid_t pid) {
  char state = 0;
  pid_t ppid = 0;
  return readStat(pid, state, ppid) && state != 'Z' && state != 'X';
}

bool waitGone(const std::vector<pid_t>& pids, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (true) {
    reapAll();  // orphans are ours to reap
    bool any = false;
    for (pid_t pid : pids) any = any || processRunning(pid);
    if (!any) return true;
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void LaunchTest::SetUp() {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  std::string templ = (fs::temp_directory_path() / "dtrrt_launch_test_XXXXXX").string();
  ASSERT_NE(::mkdtemp(templ.data()), nullptr);
  dir_ = templ;
}

void LaunchTest::TearDown() {
  launcher_.reset();  // killed and reaped
  // Whatever the test left behind: the launcher's orphans are our children now.
  for (int round = 0; round < 20; ++round) {
    const auto children = liveChildren();
    if (children.empty()) break;
    for (pid_t pid : children) {
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    reapAll();
  }
  if (HasFailure()) std::cerr << "---- launcher output ----\n" << output() << "-------------------------\n";
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

fs::path LaunchTest::writeFile(const std::string& name, const std::string& text, bool executable) {
  const fs::path path = dir_ / name;
  std::ofstream(path) << text;
  if (executable)
    fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return path;
}

void LaunchTest::start(const std::vector<std::string>& args) {
  if (launcher_) earlierOutput_ += launcher_->output();
  std::vector<std::string> argv{DTRRT_LAUNCH_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  launcher_ = proc::ChildProcess::spawn(argv, {.newProcessGroup = true});
  ASSERT_NE(launcher_, nullptr);
}

int LaunchTest::wait(std::chrono::milliseconds timeout) {
  if (!launcher_) return -1;
  const auto code = launcher_->waitExit(timeout);
  if (!code) {
    ADD_FAILURE() << "launcher did not exit within " << timeout.count() << " ms";
    return -1;  // TearDown kills it
  }
  return *code;
}

bool LaunchTest::waitForOutput(const std::string& text, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (output().find(text) != std::string::npos) return true;
    if (!launcher_ || !launcher_->running()) return output().find(text) != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::string LaunchTest::output() const {
  return earlierOutput_ + (launcher_ ? launcher_->output() : std::string());
}

std::vector<std::string> LaunchTest::outputLines() const {
  std::vector<std::string> lines;
  std::istringstream in(output());
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<pid_t> LaunchTest::readPids(const std::string& name) const {
  std::vector<pid_t> pids;
  std::ifstream in(dir_ / name);
  for (pid_t pid = 0; in >> pid;) pids.push_back(pid);
  return pids;
}

std::vector<pid_t> LaunchTest::liveChildren() const {
  std::vector<pid_t> children;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    char state = 0;
    pid_t ppid = 0;
    const auto pid = static_cast<pid_t>(std::stoi(name));
    if (readStat(pid, state, ppid) && ppid == ::getpid() && state != 'Z' && pid != launcherPid()) {
      children.push_back(pid);
    }
  }
  return children;
}

}  // namespace dtrrt::launch::testing
