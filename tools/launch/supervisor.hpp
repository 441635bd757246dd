#pragma once
// Runs a launch plan: starts nodes in dependency order once their dependencies are ready, relays their
// output, and stops them all when asked to, when a required node dies, or when an exit_with node exits.
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "launch_plan.hpp"
#include "output.hpp"

namespace dtrrt::launch {

// Exit codes of the launcher besides a node's own (exit_with) and 128 + signal (interrupted).
inline constexpr int kExitNodeFailed = 1;
inline constexpr int kExitBadConfig = 2;

class Supervisor {
 public:
  explicit Supervisor(const LaunchPlan& plan);
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;
  ~Supervisor();

  // Blocks until everything has stopped; returns the launcher's exit code.
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  struct Node {
    const PlannedNode* spec = nullptr;
    std::string prefix;
    Child child;
    bool started = false;
    bool ready = false;
    bool exited = false;
    // Latched once the exited leader's group is empty: from then on its id may belong to a stranger.
    bool group_gone = false;
    LineSplitter out, err;
    Clock::time_point started_at, next_reminder;
  };

  void startEligible();
  void start(Node& node);
  void markReady(Node& node, const char* how);
  void pollOnce();
  void readPipe(Node& node, int& fd, bool is_err);
  void printLine(Node& node, bool is_err, std::string_view line);
  void handleSignals();
  void reap();
  void onExit(Node& node, int wait_status);
  void onOptionalExit(Node& node, int wait_status);
  void onExitWith(Node& node, int wait_status);
  void checkDeadlines();
  void beginStop(int exit_code, const std::string& why);
  void killAll(bool verbose);
  void noteEmptyGroups();
  bool groupMayLive(const Node& node) const;
  bool finished() const;
  int pollTimeoutMs() const;
  void finalCleanup();
  double secondsSinceStart() const;
  bool hasDependents(const Node& node) const;

  const LaunchPlan& plan_;
  std::vector<Node> nodes_;
  int signal_fd_ = -1;
  bool stopping_ = false;
  bool killed_ = false;
  bool all_ready_reported_ = false;
  int exit_code_ = 0;
  // Per exit_group: the code of its first instance that exited with a non-zero one.
  std::map<std::string, int> group_failure_;
  Clock::time_point start_time_, kill_deadline_, give_up_deadline_;
};

}  // namespace dtrrt::launch
