// One ROS 2 action on the wire (ROS2-INTERFACES.md, 3.2-3.4): the send_goal, cancel_goal and get_result
// services and the feedback and status topics, with the goals' rules in a GoalTable. The DDS callbacks only
// queue; the node's own loop calls poll(), which answers what the table can answer at once and hands new
// goals and cancels to the navigation.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "dtrrt/transport/service.hpp"
#include "dtrrt/transport/transport.hpp"
#include "goal_table.hpp"

namespace dtrrt::navigator {

struct NavigateToPoseTypes {
  static constexpr const char* kName = "navigate_to_pose";
  using Goal = msgs::nav2_msgs::NavigateToPose_Goal;
  using Feedback = msgs::nav2_msgs::NavigateToPose_Feedback;
  using SendGoalRequest = msgs::nav2_msgs::NavigateToPose_SendGoal_Request;
  using SendGoalResponse = msgs::nav2_msgs::NavigateToPose_SendGoal_Response;
  using GetResultRequest = msgs::nav2_msgs::NavigateToPose_GetResult_Request;
  using GetResultResponse = msgs::nav2_msgs::NavigateToPose_GetResult_Response;
  using FeedbackMessage = msgs::nav2_msgs::NavigateToPose_FeedbackMessage;
};

struct NavigateThroughPosesTypes {
  static constexpr const char* kName = "navigate_through_poses";
  using Goal = msgs::nav2_msgs::NavigateThroughPoses_Goal;
  using Feedback = msgs::nav2_msgs::NavigateThroughPoses_Feedback;
  using SendGoalRequest = msgs::nav2_msgs::NavigateThroughPoses_SendGoal_Request;
  using SendGoalResponse = msgs::nav2_msgs::NavigateThroughPoses_SendGoal_Response;
  using GetResultRequest = msgs::nav2_msgs::NavigateThroughPoses_GetResult_Request;
  using GetResultResponse = msgs::nav2_msgs::NavigateThroughPoses_GetResult_Response;
  using FeedbackMessage = msgs::nav2_msgs::NavigateThroughPoses_FeedbackMessage;
};

template <class T>
class ActionServer {
 public:
  struct NewGoal {
    GoalId id{};
    typename T::Goal goal;
  };
  // What poll() hands the navigation: goals accepted since the last poll, and goals a client asked to cancel
  // (now CANCELING: bring the robot to rest, then finish them CANCELED).
  struct Events {
    std::vector<NewGoal> goals;
    std::vector<GoalId> canceling;
  };

  // `wake` runs on a DDS thread whenever a request is queued, so that the loop answers it at once rather
  // than at its next tick.
  static Expected<std::unique_ptr<ActionServer>> create(transport::Participant& p, double result_timeout_s,
                                                        std::function<void()> wake = {}) {
    std::unique_ptr<ActionServer> a(new ActionServer(result_timeout_s));
    a->wake_ = std::move(wake);
    const std::string base = std::string(T::kName) + "/_action/";
    auto send = transport::ServiceServer<typename T::SendGoalRequest, typename T::SendGoalResponse>::create(
        p, base + "send_goal", a->queueInto(a->sendGoals_));
    if (!send) return Error{send.error()};
    auto cancel =
        transport::ServiceServer<msgs::action_msgs::CancelGoal_Request,
                                 msgs::action_msgs::CancelGoal_Response>::create(p, base + "cancel_goal",
                                                                                 a->queueInto(a->cancels_));
    if (!cancel) return Error{cancel.error()};
    auto result =
        transport::ServiceServer<typename T::GetResultRequest, typename T::GetResultResponse>::create(
            p, base + "get_result", a->queueInto(a->results_));
    if (!result) return Error{result.error()};
    auto feedback = p.createPublisher<typename T::FeedbackMessage>(
        base + "feedback", transport::qos(transport::QosProfile::kCommand));
    if (!feedback) return Error{feedback.error()};
    // rcl_action_qos_profile_status_default: reliable, transient-local, keep-last 1.
    transport::QosSettings sq;
    sq.durability = transport::Durability::kTransientLocal;
    auto status = p.createPublisher<msgs::action_msgs::GoalStatusArray>(base + "status", sq);
    if (!status) return Error{status.error()};
    a->send_ = std::move(send.value());
    a->cancel_ = std::move(cancel.value());
    a->result_ = std::move(result.value());
    a->feedback_ = std::move(feedback.value());
    a->status_ = std::move(status.value());
    a->publishStatus();
    return a;
  }

  // Answers what is queued. Replies that cannot go out (a client gone) are dropped with a warning in
  // `errors`.
  Events poll(double now_s, std::vector<std::string>& errors) {
    decltype(sendGoals_) goals;
    decltype(cancels_) cancels;
    decltype(results_) results;
    {
      std::lock_guard l(inbox_);
      goals.swap(sendGoals_);
      cancels.swap(cancels_);
      results.swap(results_);
    }
    Events ev;
    bool changed = false;
    for (auto& [req, rid] : goals) {
      typename T::SendGoalResponse rep;
      const Stamp at = stampOf(now_s);
      rep.accepted = table_.accept(req.goal_id.uuid, at);
      rep.stamp.sec = at.sec;
      rep.stamp.nanosec = at.nanosec;
      if (auto r = send_->reply(rid, rep); !r) errors.push_back(r.error());
      if (!rep.accepted) continue;
      table_.execute(req.goal_id.uuid);
      ev.goals.push_back({req.goal_id.uuid, std::move(req.goal)});
      changed = true;
    }
    for (auto& [req, rid] : cancels) {
      const CancelReply c = table_.cancel(req.goal_info.goal_id.uuid,
                                          Stamp{req.goal_info.stamp.sec, req.goal_info.stamp.nanosec});
      msgs::action_msgs::CancelGoal_Response rep;
      rep.return_code = static_cast<std::int8_t>(c.code);
      for (const GoalInfo& g : c.canceling) {
        msgs::action_msgs::GoalInfo info;
        info.goal_id.uuid = g.id;
        info.stamp.sec = g.accepted.sec;
        info.stamp.nanosec = g.accepted.nanosec;
        rep.goals_canceling.push_back(info);
        ev.canceling.push_back(g.id);
      }
      changed = changed || !c.canceling.empty();
      if (auto r = cancel_->reply(rid, rep); !r) errors.push_back(r.error());
    }
    for (auto& [req, rid] : results) {
      const Token token = nextToken_++;
      if (auto now = table_.result(req.goal_id.uuid, token)) {
        answer(*now, rid, errors);
      } else {
        heldResults_.emplace(token, rid);
      }
    }
    if (table_.expire(now_s) > 0) changed = true;
    if (changed) publishStatus();
    return ev;
  }

  // Ends a goal; its held get_result requests are answered now.
  void finish(const GoalId& id, GoalState state, Outcome outcome, double now_s,
              std::vector<std::string>& errors) {
    for (const Answer& a : table_.finish(id, state, std::move(outcome), now_s)) {
      auto it = heldResults_.find(a.token);
      if (it == heldResults_.end()) continue;
      answer(a, it->second, errors);
      heldResults_.erase(it);
    }
    publishStatus();
  }

  Expected<void> publishFeedback(const GoalId& id, const typename T::Feedback& feedback) {
    typename T::FeedbackMessage m;
    m.goal_id.uuid = id;
    m.feedback = feedback;
    return feedback_->publish(m);
  }

  std::optional<GoalState> state(const GoalId& id) const { return table_.state(id); }
  const GoalTable& table() const { return table_; }

 private:
  explicit ActionServer(double result_timeout_s) : table_(result_timeout_s) {}

  // One service's callback, on a DDS thread: queue the request, then wake the loop.
  template <class Req>
  auto queueInto(std::deque<std::pair<Req, transport::RequestId>>& queue) {
    return [this, &queue](const Req& req, const transport::RequestId& id) {
      {
        std::lock_guard l(inbox_);
        queue.emplace_back(req, id);
      }
      if (wake_) wake_();
    };
  }

  void answer(const Answer& a, const transport::RequestId& rid, std::vector<std::string>& errors) {
    typename T::GetResultResponse rep;
    rep.status = static_cast<std::int8_t>(a.state);
    rep.result.error_code = a.outcome.error_code;
    rep.result.error_msg = a.outcome.error_msg;
    if (auto r = result_->reply(rid, rep); !r) errors.push_back(r.error());
  }

  void publishStatus() {
    msgs::action_msgs::GoalStatusArray arr;
    for (const auto& [info, st] : table_.statusList()) {
      msgs::action_msgs::GoalStatus s;
      s.goal_info.goal_id.uuid = info.id;
      s.goal_info.stamp.sec = info.accepted.sec;
      s.goal_info.stamp.nanosec = info.accepted.nanosec;
      s.status = static_cast<std::int8_t>(st);
      arr.status_list.push_back(s);
    }
    (void)status_->publish(arr);
  }

  GoalTable table_;
  std::function<void()> wake_;
  Token nextToken_ = 1;
  std::map<Token, transport::RequestId> heldResults_;
  std::mutex inbox_;
  std::deque<std::pair<typename T::SendGoalRequest, transport::RequestId>> sendGoals_;
  std::deque<std::pair<msgs::action_msgs::CancelGoal_Request, transport::RequestId>> cancels_;
  std::deque<std::pair<typename T::GetResultRequest, transport::RequestId>> results_;
  std::unique_ptr<transport::ServiceServer<typename T::SendGoalRequest, typename T::SendGoalResponse>> send_;
  std::unique_ptr<
      transport::ServiceServer<msgs::action_msgs::CancelGoal_Request, msgs::action_msgs::CancelGoal_Response>>
      cancel_;
  std::unique_ptr<transport::ServiceServer<typename T::GetResultRequest, typename T::GetResultResponse>>
      result_;
  std::unique_ptr<transport::Publisher<typename T::FeedbackMessage>> feedback_;
  std::unique_ptr<transport::Publisher<msgs::action_msgs::GoalStatusArray>> status_;
};

}  // namespace dtrrt::navigator
