#include "goal_table.hpp"

#include <algorithm>
#include <cmath>

namespace dtrrt::navigator {

bool isTerminal(GoalState s) {
  return s == GoalState::kSucceeded || s == GoalState::kCanceled || s == GoalState::kAborted;
}

const char* toString(GoalState s) {
  switch (s) {
    case GoalState::kUnknown:
      return "UNKNOWN";
    case GoalState::kAccepted:
      return "ACCEPTED";
    case GoalState::kExecuting:
      return "EXECUTING";
    case GoalState::kCanceling:
      return "CANCELING";
    case GoalState::kSucceeded:
      return "SUCCEEDED";
    case GoalState::kCanceled:
      return "CANCELED";
    case GoalState::kAborted:
      return "ABORTED";
  }
  return "?";
}

Stamp stampOf(double seconds) {
  const double whole = std::floor(seconds);
  Stamp s;
  s.sec = static_cast<std::int32_t>(whole);
  s.nanosec = static_cast<std::uint32_t>(std::min(999999999.0, std::round((seconds - whole) * 1e9)));
  return s;
}

bool GoalTable::accept(const GoalId& id, Stamp accepted_at) {
  if (goals_.count(id)) return false;
  Entry e;
  e.info = {id, accepted_at};
  e.order = next_++;
  goals_.emplace(id, std::move(e));
  return true;
}

bool GoalTable::execute(const GoalId& id) {
  auto it = goals_.find(id);
  if (it == goals_.end() || it->second.state != GoalState::kAccepted) return false;
  it->second.state = GoalState::kExecuting;
  return true;
}

std::vector<Answer> GoalTable::finish(const GoalId& id, GoalState state, Outcome outcome, double now_s) {
  auto it = goals_.find(id);
  if (it == goals_.end() || isTerminal(it->second.state) || !isTerminal(state)) return {};
  Entry& e = it->second;
  e.state = state;
  e.outcome = std::move(outcome);
  e.ended_at_s = now_s;
  std::vector<Answer> answers;
  for (Token t : e.waiting) answers.push_back({t, e.state, e.outcome});
  e.waiting.clear();
  return answers;
}

CancelReply GoalTable::cancel(const GoalId& id, Stamp stamp) {
  const bool zero_id = id == GoalId{};
  const bool zero_stamp = stamp == Stamp{};
  CancelReply reply;
  auto cancelOne = [&](Entry& e) {
    if (isTerminal(e.state)) return;
    e.state = GoalState::kCanceling;  // already CANCELING: listed again, as rcl does
    reply.canceling.push_back(e.info);
  };
  if (!zero_id && zero_stamp) {
    auto it = goals_.find(id);
    if (it == goals_.end()) return {CancelCode::kUnknownGoalId, {}};
    if (isTerminal(it->second.state)) return {CancelCode::kGoalTerminated, {}};
    cancelOne(it->second);
    return reply;
  }
  for (auto& [gid, e] : goals_) {
    const bool by_stamp = !zero_stamp && e.info.accepted.seconds() <= stamp.seconds();
    if ((zero_id && zero_stamp) || by_stamp || (!zero_id && gid == id)) cancelOne(e);
  }
  // action_msgs: ERROR_REJECTED when no goal moved to CANCELING.
  if (reply.canceling.empty()) reply.code = CancelCode::kRejected;
  return reply;
}

std::optional<Answer> GoalTable::result(const GoalId& id, Token token) {
  auto it = goals_.find(id);
  if (it == goals_.end()) return Answer{token, GoalState::kUnknown, {}};
  if (isTerminal(it->second.state)) return Answer{token, it->second.state, it->second.outcome};
  it->second.waiting.push_back(token);
  return std::nullopt;
}

std::size_t GoalTable::expire(double now_s) {
  return std::erase_if(goals_, [&](const auto& kv) {
    return isTerminal(kv.second.state) && now_s - kv.second.ended_at_s > resultTimeout_;
  });
}

std::optional<GoalState> GoalTable::state(const GoalId& id) const {
  auto it = goals_.find(id);
  if (it == goals_.end()) return std::nullopt;
  return it->second.state;
}

std::vector<std::pair<GoalInfo, GoalState>> GoalTable::statusList() const {
  std::vector<const Entry*> entries;
  for (const auto& [id, e] : goals_) entries.push_back(&e);
  std::sort(entries.begin(), entries.end(),
            [](const Entry* a, const Entry* b) { return a->order < b->order; });
  std::vector<std::pair<GoalInfo, GoalState>> out;
  for (const Entry* e : entries) out.emplace_back(e->info, e->state);
  return out;
}

std::vector<GoalId> GoalTable::active() const {
  std::vector<GoalId> out;
  for (const auto& [info, st] : statusList()) {
    if (!isTerminal(st)) out.push_back(info.id);
  }
  return out;
}

}  // namespace dtrrt::navigator
