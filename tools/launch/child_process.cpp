#include "child_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace dtrrt::launch {
namespace {

struct Pipe {
  int read = -1;
  int write = -1;
};

bool openPipe(Pipe& p) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return false;
  p = {fds[0], fds[1]};
  return true;
}

void closeFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

std::vector<std::string> childEnvironment(const PlannedNode& node) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    if (!node.env.count(entry.substr(0, entry.find('=')))) env.push_back(entry);
  }
  for (const auto& [key, value] : node.env) env.push_back(key + "=" + value);
  return env;
}

std::vector<char*> cStrings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Runs in the child between fork and exec: async-signal-safe calls only.
[[noreturn]] void execInChild(const char* path, char* const* argv, char* const* envp, pid_t launcher, int out,
                              int err, int status) {
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != launcher) ::_exit(127);  // the launcher died before prctl took effect
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
  ::dup2(out, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  // The launcher blocks and ignores signals for its own loop; a node starts from the defaults.
  sigset_t none;
  ::sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  for (int sig : {SIGINT, SIGTERM, SIGPIPE, SIGCHLD, SIGHUP, SIGQUIT}) ::signal(sig, SIG_DFL);
  ::execve(path, argv, envp);
  const int error = errno;
  [[maybe_unused]] auto n = ::write(status, &error, sizeof error);
  ::_exit(127);
}

// Blocks until the child has exec'd (status pipe closed by O_CLOEXEC) or reported why it could not.
int waitForExec(int status_fd) {
  int error = 0;
  ssize_t n = 0;
  do {
    n = ::read(status_fd, &error, sizeof error);
  } while (n < 0 && errno == EINTR);
  return n == static_cast<ssize_t>(sizeof error) ? error : 0;
}

}  // namespace

Expected<Child> spawnChild(const PlannedNode& node) {
  std::vector<std::string> args = node.argv;
  std::vector<std::string> env = childEnvironment(node);
  const std::vector<char*> argv = cStrings(args);
  const std::vector<char*> envp = cStrings(env);
  Pipe out, err, status;
  if (!openPipe(out) || !openPipe(err) || !openPipe(status)) {
    for (int* fd : {&out.read, &out.write, &err.read, &err.write, &status.read, &status.write}) closeFd(*fd);
    return Expected<Child>::failure(std::string("cannot create pipes: ") + std::strerror(errno));
  }
  const pid_t launcher = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) execInChild(argv[0], argv.data(), envp.data(), launcher, out.write, err.write, status.write);
  const int fork_errno = errno;
  for (int* fd : {&out.write, &err.write, &status.write}) closeFd(*fd);
  if (pid < 0) {
    for (int* fd : {&out.read, &err.read, &status.read}) closeFd(*fd);
    return Expected<Child>::failure(std::string("fork failed: ") + std::strerror(fork_errno));
  }
  ::setpgid(pid, pid);  // also here, so that the group exists before we might signal it
  const int exec_errno = waitForExec(status.read);
  closeFd(status.read);
  if (exec_errno != 0) {
    ::waitpid(pid, nullptr, 0);
    for (int* fd : {&out.read, &err.read}) closeFd(*fd);
    return Expected<Child>::failure("cannot exec " + node.exec_path.string() + ": " +
                                    std::strerror(exec_errno));
  }
  for (int fd : {out.read, err.read}) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  return Child{pid, out.read, err.read};
}

bool signalGroup(pid_t pgid, int sig) {
  return pgid > 0 && ::kill(-pgid, sig) == 0;
}

bool groupAlive(pid_t pgid) {
  return pgid > 0 && (::kill(-pgid, 0) == 0 || errno == EPERM);
}

std::string describeStatus(int wait_status) {
  if (WIFEXITED(wait_status)) return "exit code " + std::to_string(WEXITSTATUS(wait_status));
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    const char* name = ::strsignal(sig);
    return "signal " + std::to_string(sig) + " (" + (name ? name : "?") + ")";
  }
  return "status " + std::to_string(wait_status);
}

int exitCodeOf(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return 1;
}

}  // namespace dtrrt::launch
