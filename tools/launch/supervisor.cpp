#include "supervisor.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace dtrrt::launch {
namespace {

constexpr auto kReminderPeriod = std::chrono::seconds(5);
constexpr auto kGiveUpAfterKill = std::chrono::seconds(2);

// The signals the loop reads from a signalfd instead of taking them asynchronously.
sigset_t loopSignals() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) sigaddset(&set, sig);
  return set;
}

int openSignalFd() {
  const sigset_t set = loopSignals();
  ::sigprocmask(SIG_BLOCK, &set, nullptr);
  return ::signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
}

std::string regexHint(const PlannedNode& spec) {
  return "/" + spec.ready_pattern + "/";
}

// std::regex can throw on a pathological pattern and input (error_complexity, error_stack): that is no match.
bool matchesReady(const PlannedNode& spec, std::string_view line) {
  try {
    return std::regex_search(line.begin(), line.end(), spec.ready);
  } catch (const std::regex_error& e) {
    spdlog::warn("{}: matching {} failed on a line ({})", spec.name, regexHint(spec), e.what());
    return false;
  }
}

}  // namespace

Supervisor::Supervisor(const LaunchPlan& plan) : plan_(plan), nodes_(plan.nodes.size()) {
  std::vector<std::string> names;
  for (const auto& spec : plan.nodes) names.push_back(spec.name);
  const std::size_t width = prefixWidth(names);
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    nodes_[i].spec = &plan.nodes[i];
    nodes_[i].prefix = makePrefix(plan.nodes[i].name, width);
  }
}

Supervisor::~Supervisor() {
  if (signal_fd_ >= 0) ::close(signal_fd_);
}

double Supervisor::secondsSinceStart() const {
  return std::chrono::duration<double>(Clock::now() - start_time_).count();
}

int Supervisor::run() {
  start_time_ = Clock::now();
  signal_fd_ = openSignalFd();
  if (signal_fd_ < 0) {
    spdlog::error("cannot create a signalfd: {}", std::strerror(errno));
    return kExitNodeFailed;
  }
  ::signal(SIGPIPE, SIG_IGN);  // a closed stdout must not kill the launcher before it has stopped the nodes
  // Orphaned grandchildren come to us, so that they can be reaped rather than linger.
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  spdlog::info("starting {} node(s) on domain {}, namespace '{}'", nodes_.size(), plan_.domain, plan_.ns);
  try {
    while (true) {
      if (!stopping_) startEligible();
      if (finished()) break;
      pollOnce();
      reap();
      noteEmptyGroups();
      checkDeadlines();
    }
  } catch (const std::exception& e) {
    spdlog::error("launcher failure: {}; killing all nodes", e.what());  // the nodes must not outlive us
    stopping_ = true;
    exit_code_ = kExitNodeFailed;
  }
  finalCleanup();
  return exit_code_;
}

// Starting a node without a `ready` pattern makes it ready at once, which may free its dependents: go round
// until nothing more can start.
void Supervisor::startEligible() {
  for (bool started_one = true; started_one && !stopping_;) {
    started_one = false;
    for (auto& node : nodes_) {
      if (node.started || stopping_) continue;
      const bool deps_ready = std::all_of(node.spec->after.begin(), node.spec->after.end(),
                                          [&](std::size_t dep) { return nodes_[dep].ready; });
      if (!deps_ready) continue;
      start(node);
      started_one = true;
    }
  }
}

void Supervisor::start(Node& node) {
  node.started = true;
  node.started_at = Clock::now();
  node.next_reminder = node.started_at + kReminderPeriod;
  auto child = spawnChild(*node.spec);
  if (!child.ok()) {
    node.exited = true;
    node.group_gone = true;
    spdlog::error("{}: {}", node.spec->name, child.error());
    if (node.spec->required || node.spec->exit_with || hasDependents(node)) {
      beginStop(kExitNodeFailed, "node '" + node.spec->name + "' could not start");
    }
    return;
  }
  node.child = child.value();
  spdlog::info("started {} (pid {}, {}): {}", node.spec->name, node.child.pid, node.spec->dds,
               displayCommand(node.spec->argv));
  if (node.spec->ready_pattern.empty()) markReady(node, "started");
}

void Supervisor::markReady(Node& node, const char* how) {
  if (node.ready) return;
  node.ready = true;
  const double secs = std::chrono::duration<double>(Clock::now() - node.started_at).count();
  spdlog::info("{} ready ({}, {:.2f} s)", node.spec->name, how, secs);
  if (!all_ready_reported_ &&
      std::all_of(nodes_.begin(), nodes_.end(), [](const Node& n) { return n.ready; })) {
    all_ready_reported_ = true;
    spdlog::info("all {} node(s) ready after {:.2f} s", nodes_.size(), secondsSinceStart());
  }
}

bool Supervisor::hasDependents(const Node& node) const {
  const auto index = static_cast<std::size_t>(&node - nodes_.data());
  return std::any_of(plan_.nodes.begin(), plan_.nodes.end(), [&](const PlannedNode& other) {
    return std::find(other.after.begin(), other.after.end(), index) != other.after.end();
  });
}

void Supervisor::pollOnce() {
  std::vector<pollfd> fds{{signal_fd_, POLLIN, 0}};
  std::vector<std::pair<Node*, bool>> owners{{nullptr, false}};
  for (auto& node : nodes_) {
    if (node.child.out_fd >= 0)
      fds.push_back({node.child.out_fd, POLLIN, 0}), owners.push_back({&node, false});
    if (node.child.err_fd >= 0)
      fds.push_back({node.child.err_fd, POLLIN, 0}), owners.push_back({&node, true});
  }
  const int n = ::poll(fds.data(), fds.size(), pollTimeoutMs());
  if (n <= 0) return;
  for (std::size_t i = 1; i < fds.size(); ++i) {
    if (fds[i].revents == 0) continue;
    auto& [node, is_err] = owners[i];
    readPipe(*node, is_err ? node->child.err_fd : node->child.out_fd, is_err);
  }
  if (fds[0].revents & POLLIN) handleSignals();
}

// Reads all that is there now; closes the pipe at end of stream.
void Supervisor::readPipe(Node& node, int& fd, bool is_err) {
  if (fd < 0) return;
  LineSplitter& splitter = is_err ? node.err : node.out;
  const auto on_line = [&](std::string_view line) { printLine(node, is_err, line); };
  char buffer[8192];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      splitter.feed(std::string_view(buffer, static_cast<std::size_t>(n)), on_line);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;
    splitter.finish(on_line);  // end of stream or a read error: either way nothing more will come
    ::close(fd);
    fd = -1;
    return;
  }
}

void Supervisor::printLine(Node& node, bool is_err, std::string_view line) {
  writePrefixed(is_err ? STDERR_FILENO : STDOUT_FILENO, node.prefix, line);
  if (!node.ready && !node.exited && !node.spec->ready_pattern.empty() && matchesReady(*node.spec, line)) {
    markReady(node, "output matched");
  }
}

void Supervisor::handleSignals() {
  signalfd_siginfo info{};
  while (::read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
    const int sig = static_cast<int>(info.ssi_signo);
    if (sig == SIGCHLD) continue;  // reap() runs after every poll
    if (stopping_) {
      spdlog::warn("{} again: killing all nodes now", ::strsignal(sig));
      killAll(true);
      continue;
    }
    beginStop(128 + sig, std::string("received ") + ::strsignal(sig));
  }
}

void Supervisor::reap() {
  int status = 0;
  pid_t pid = 0;
  while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
    auto it = std::find_if(nodes_.begin(), nodes_.end(), [&](const Node& n) { return n.child.pid == pid; });
    if (it == nodes_.end() || it->exited) continue;  // an orphaned grandchild, now reaped
    // Print what the node wrote before it died ahead of the news that it died.
    readPipe(*it, it->child.out_fd, false);
    readPipe(*it, it->child.err_fd, true);
    it->exited = true;
    onExit(*it, status);
  }
}

void Supervisor::onExit(Node& node, int wait_status) {
  const std::string& name = node.spec->name;
  const std::string status = describeStatus(wait_status);
  if (stopping_) {
    spdlog::info("{} stopped ({})", name, status);
  } else if (node.spec->exit_with) {
    onExitWith(node, wait_status);
  } else if (node.spec->required) {
    spdlog::error("required node {} died ({})", name, status);
    beginStop(kExitNodeFailed, "required node " + name + " died");
  } else {
    onOptionalExit(node, wait_status);
  }
}

// An exit_with node ends the run with its exit code. The instances of an exit_with per_robot node end it
// together: each robot finishes its own run, so the set stops once the last has exited, with the code of the
// first that failed (0 when none did).
void Supervisor::onExitWith(Node& node, int wait_status) {
  const std::string& name = node.spec->name;
  const std::string status = describeStatus(wait_status);
  const std::string& group = node.spec->exit_group;
  if (group.empty()) {
    spdlog::info("{} exited ({}); it is exit_with: stopping the others", name, status);
    beginStop(exitCodeOf(wait_status), name + " finished");
    return;
  }
  if (const int code = exitCodeOf(wait_status); code != 0) group_failure_.emplace(group, code);
  const auto running = std::count_if(nodes_.begin(), nodes_.end(), [&](const Node& other) {
    return other.spec->exit_group == group && !other.exited;
  });
  if (running > 0) {
    spdlog::info("{} exited ({}); exit_with: waiting for {} more instance(s) of {}", name, status, running,
                 group);
    // Like a one-shot step: a clean finish frees whatever waits for this instance.
    if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0) markReady(node, "finished");
    return;
  }
  const auto failure = group_failure_.find(group);
  spdlog::info("{} exited ({}); it is the last exit_with instance of {}: stopping the others", name, status,
               group);
  beginStop(failure == group_failure_.end() ? 0 : failure->second,
            "every instance of " + group + " finished");
}

// A node that is not required may finish; one that finishes cleanly before it is ready counts as ready.
void Supervisor::onOptionalExit(Node& node, int wait_status) {
  const std::string& name = node.spec->name;
  const bool clean = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  if (clean) {
    spdlog::info("{} finished ({})", name, describeStatus(wait_status));
    markReady(node, "finished");
    return;
  }
  spdlog::warn("{} (not required) exited ({})", name, describeStatus(wait_status));
  if (!node.ready && hasDependents(node)) {
    beginStop(kExitNodeFailed, name + " failed before it was ready, and other nodes wait for it");
  }
}

void Supervisor::checkDeadlines() {
  const auto now = Clock::now();
  if (stopping_) {
    if (!killed_ && now >= kill_deadline_) killAll(true);
    return;
  }
  for (auto& node : nodes_) {
    if (!node.started || node.ready || node.exited) continue;
    const double waited = std::chrono::duration<double>(now - node.started_at).count();
    if (node.spec->ready_timeout_s > 0.0 && waited >= node.spec->ready_timeout_s) {
      spdlog::error("{} not ready after {:.1f} s (no output line matched {})", node.spec->name, waited,
                    regexHint(*node.spec));
      beginStop(kExitNodeFailed, node.spec->name + " was not ready in time");
      return;
    }
    if (now >= node.next_reminder) {
      node.next_reminder = now + kReminderPeriod;
      spdlog::info("still waiting for {} to print a line matching {} ({:.0f} s)", node.spec->name,
                   regexHint(*node.spec), waited);
    }
  }
}

void Supervisor::beginStop(int exit_code, const std::string& why) {
  if (stopping_) return;
  stopping_ = true;
  exit_code_ = exit_code;
  kill_deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(plan_.grace_period_s));
  spdlog::info("{}: stopping all nodes (grace {:.1f} s)", why, plan_.grace_period_s);
  for (auto& node : nodes_) {
    if (groupMayLive(node)) signalGroup(node.child.pid, node.spec->stop_signal);
  }
}

void Supervisor::killAll(bool verbose) {
  if (!killed_) give_up_deadline_ = Clock::now() + kGiveUpAfterKill;
  killed_ = true;
  for (auto& node : nodes_) {
    if (!groupMayLive(node) || !groupAlive(node.child.pid)) continue;
    if (verbose) {
      spdlog::warn("{} still running after the grace period: sending SIGKILL to its process group",
                   node.exited ? "processes started by " + node.spec->name : node.spec->name);
    }
    signalGroup(node.child.pid, SIGKILL);
  }
}

// Called often (every poll, at most 1 s apart), so that a group id is never used after the group is gone.
void Supervisor::noteEmptyGroups() {
  for (auto& node : nodes_) {
    if (node.exited && !node.group_gone && !groupAlive(node.child.pid)) node.group_gone = true;
  }
}

// A node's group id is ours while its leader is unreaped or, after that, until the group is seen empty.
bool Supervisor::groupMayLive(const Node& node) const {
  return node.started && node.child.pid > 0 && !node.group_gone;
}

bool Supervisor::finished() const {
  const bool all_gone = std::all_of(nodes_.begin(), nodes_.end(),
                                    [](const Node& n) { return !n.started || (n.exited && n.group_gone); });
  if (!stopping_) return all_gone;
  return all_gone || (killed_ && Clock::now() >= give_up_deadline_);
}

int Supervisor::pollTimeoutMs() const {
  // While stopping, a node's leader may be gone while its children linger; look again soon.
  if (stopping_) return 50;
  auto next = Clock::now() + std::chrono::seconds(1);
  for (const auto& node : nodes_) {
    if (!node.started || node.ready || node.exited) continue;
    next = std::min(next, node.next_reminder);
    if (node.spec->ready_timeout_s > 0.0) {
      next = std::min(next, node.started_at + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>(node.spec->ready_timeout_s)));
    }
  }
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(ms + 1, 0, 1000));
}

void Supervisor::finalCleanup() {
  killAll(false);  // nothing of ours outlives the launcher, whatever ended the run
  for (auto& node : nodes_) {
    readPipe(node, node.child.out_fd, false);
    readPipe(node, node.child.err_fd, true);
    for (int* fd : {&node.child.out_fd, &node.child.err_fd}) {
      if (*fd >= 0) ::close(*fd);
      *fd = -1;
    }
    node.out.finish([&](std::string_view l) { printLine(node, false, l); });
    node.err.finish([&](std::string_view l) { printLine(node, true, l); });
  }
  const auto deadline = Clock::now() + kGiveUpAfterKill;
  while (Clock::now() < deadline) {
    const pid_t pid = ::waitpid(-1, nullptr, WNOHANG);
    if (pid < 0) break;  // ECHILD: nothing left
    if (pid == 0) ::usleep(10000);
  }
  spdlog::info("all nodes stopped; exit code {}", exit_code_);
}

}  // namespace dtrrt::launch
