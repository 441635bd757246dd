// The goals an action server holds, with ROS 2's rules for them (rcl action_server.c, rclcpp_action
// server.cpp): states, the cancel policy, results kept for a while after a goal ends, and result requests
// held until their goal ends. No DDS: the node turns requests into calls and answers with what comes back.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dtrrt::navigator {

using GoalId = std::array<std::uint8_t, 16>;

// action_msgs/GoalStatus values.
enum class GoalState : std::int8_t {
  kUnknown = 0,
  kAccepted = 1,
  kExecuting = 2,
  kCanceling = 3,
  kSucceeded = 4,
  kCanceled = 5,
  kAborted = 6,
};

bool isTerminal(GoalState s);
const char* toString(GoalState s);

// builtin_interfaces/Time.
struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  double seconds() const { return sec + nanosec * 1e-9; }
  bool operator==(const Stamp&) const = default;
};
Stamp stampOf(double seconds);

// A goal's end, as Nav2's results give it (error_code 0 when it succeeded).
struct Outcome {
  std::uint16_t error_code = 0;
  std::string error_msg;
};

struct GoalInfo {
  GoalId id{};
  Stamp accepted;
};

// action_msgs/CancelGoal return codes.
enum class CancelCode : std::int8_t { kNone = 0, kRejected = 1, kUnknownGoalId = 2, kGoalTerminated = 3 };

struct CancelReply {
  CancelCode code = CancelCode::kNone;
  std::vector<GoalInfo> canceling;  // the goals that moved to CANCELING (or were already there)
};

// A get_result request the node will answer: its own token (the node maps it to the request's identity).
using Token = std::uint64_t;

struct Answer {
  Token token = 0;
  GoalState state = GoalState::kUnknown;
  Outcome outcome;
};

class GoalTable {
 public:
  // Jazzy keeps a result 10 s after its goal ends (rcl >= 5.6); Humble 15 min.
  explicit GoalTable(double result_timeout_s = 10.0) : resultTimeout_(result_timeout_s) {}

  // A new goal, ACCEPTED; false for a UUID already held.
  bool accept(const GoalId& id, Stamp accepted_at);
  // ACCEPTED -> EXECUTING. Moves that rcl refuses (from a terminal state, or backwards) return false.
  bool execute(const GoalId& id);
  // Ends a goal (SUCCEEDED, CANCELED or ABORTED) at `now_s` and answers every held result request of it.
  std::vector<Answer> finish(const GoalId& id, GoalState state, Outcome outcome, double now_s);

  // rcl's policy: a UUID with a zero stamp cancels that goal; a zero UUID with a zero stamp cancels all; a
  // stamp cancels the goals accepted at or before it, and the UUID too.
  CancelReply cancel(const GoalId& id, Stamp stamp);

  // get_result: answered now when the goal has ended (or is unknown: STATUS_UNKNOWN), else held.
  std::optional<Answer> result(const GoalId& id, Token token);

  // Drops ended goals older than the result timeout (their held requests were answered when they ended);
  // returns how many it dropped.
  std::size_t expire(double now_s);

  std::optional<GoalState> state(const GoalId& id) const;
  // Every goal held, ended ones included until they expire (what the status topic carries), oldest first.
  std::vector<std::pair<GoalInfo, GoalState>> statusList() const;
  // The goals not yet ended, oldest first.
  std::vector<GoalId> active() const;

 private:
  struct Entry {
    GoalInfo info;
    GoalState state = GoalState::kAccepted;
    Outcome outcome;
    double ended_at_s = 0.0;
    std::vector<Token> waiting;
    std::uint64_t order = 0;
  };
  std::map<GoalId, Entry> goals_;
  std::uint64_t next_ = 0;
  double resultTimeout_;
};

}  // namespace dtrrt::navigator
