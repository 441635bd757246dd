#pragma once
// Runs a launch plan: starts nodes in dependency order once their dependencies are ready, relays their
// output, and stops them all when asked to, when a required node dies, or when an exit_with node exits.
#include <chrono>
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
    LineSplitter out, err;
    Clock::time_point started_at, next_reminder;
  };

  void start_eligible();
  void start(Node& node);
  void mark_ready(Node& node, const char* how);
  void poll_once();
  void read_pipe(Node& node, int& fd, bool is_err);
  void print_line(Node& node, bool is_err, std::string_view line);
  void handle_signals();
  void reap();
  void on_exit(Node& node, int wait_status);
  void on_optional_exit(Node& node, int wait_status);
  void check_deadlines();
  void begin_stop(int exit_code, const std::string& why);
  void kill_all(bool verbose);
  bool finished() const;
  int poll_timeout_ms() const;
  void final_cleanup();
  double seconds_since_start() const;
  bool has_dependents(const Node& node) const;

  const LaunchPlan& plan_;
  std::vector<Node> nodes_;
  int signal_fd_ = -1;
  bool stopping_ = false;
  bool killed_ = false;
  bool all_ready_reported_ = false;
  int exit_code_ = 0;
  Clock::time_point start_time_, kill_deadline_, give_up_deadline_;
};

}  // namespace dtrrt::launch
