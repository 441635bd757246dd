#include "navigator_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "dtrrt/runtime/node_runtime.hpp"
#include "navigator_adapter.hpp"

namespace dtrrt::navigator {
namespace {

using transport::QosProfile;

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string shortId(const GoalId& id) {
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (int k = 0; k < 4; ++k) {
    s += hex[id[k] >> 4];
    s += hex[id[k] & 15];
  }
  return s;
}

}  // namespace

Expected<std::unique_ptr<NavigatorNode>> NavigatorNode::create(const NavigatorParams& params,
                                                               const transport::TransportOptions& transport) {
  std::unique_ptr<NavigatorNode> n(new NavigatorNode(params));
  auto p = transport::Participant::create(transport);
  if (!p) return Error{p.error()};
  n->participant_ = std::move(p.value());
  auto& part = *n->participant_;
  NavigatorNode* self = n.get();
  auto toPose =
      ActionServer<NavigateToPoseTypes>::create(part, params.result_timeout_s, [self] { self->wake(); });
  if (!toPose) return Error{"navigate_to_pose: " + toPose.error()};
  n->toPose_ = std::move(toPose.value());
  auto through = ActionServer<NavigateThroughPosesTypes>::create(part, params.result_timeout_s,
                                                                 [self] { self->wake(); });
  if (!through) return Error{"navigate_through_poses: " + through.error()};
  n->throughPoses_ = std::move(through.value());
  auto target = part.createPublisher<msgs::geometry_msgs::PoseStamped>("goal_pose", QosProfile::kGoal);
  if (!target) return Error{"goal_pose: " + target.error()};
  n->targetPub_ = std::move(target.value());
  auto planner = part.createSubscriber<msgs::dtrrt_msgs::PlannerStatus>(
      "planner_status", QosProfile::kCommand,
      std::function<void(const msgs::dtrrt_msgs::PlannerStatus&)>([self](const auto& s) {
        std::lock_guard l(self->latestMutex_);
        self->planner_ = plannerView(s);
      }));
  if (!planner) return Error{"planner_status: " + planner.error()};
  n->plannerSub_ = std::move(planner.value());
  auto controller = part.createSubscriber<msgs::dtrrt_msgs::ControllerStatus>(
      "controller_status", QosProfile::kSensor,
      std::function<void(const msgs::dtrrt_msgs::ControllerStatus&)>([self](const auto& s) {
        std::lock_guard l(self->latestMutex_);
        self->robot_ = robotView(s);
      }));
  if (!controller) return Error{"controller_status: " + controller.error()};
  n->controllerSub_ = std::move(controller.value());
  spdlog::info("navigator ready: actions navigate_to_pose and navigate_through_poses, targets on {}",
               n->targetPub_->topic());
  return n;
}

void NavigatorNode::startGoal(Which which, const GoalId& id, std::vector<Pose> poses, const std::string& bad,
                              double now) {
  if (current_ != Which::kNone && navigation_.active()) {
    // As Nav2's navigators do: the running goal is aborted, and its result says why.
    end(current_, currentId_, GoalState::kAborted,
        {kErrorUnknown, "preempted by a newer goal " + shortId(id)}, now);
  }
  current_ = which;
  currentId_ = id;
  spdlog::info("goal {} accepted: {} pose(s), the first at ({:.2f}, {:.2f})", shortId(id), poses.size(),
               poses.empty() ? 0.0 : poses.front().x, poses.empty() ? 0.0 : poses.front().y);
  apply(navigation_.start(std::move(poses), now, bad), now);
}

void NavigatorNode::end(Which which, const GoalId& id, GoalState state, Outcome outcome, double now) {
  std::vector<std::string> errors;
  const std::string msg = outcome.error_msg;
  if (which == Which::kToPose) toPose_->finish(id, state, std::move(outcome), now, errors);
  if (which == Which::kThroughPoses) throughPoses_->finish(id, state, std::move(outcome), now, errors);
  for (const auto& e : errors) spdlog::warn("result of goal {}: {}", shortId(id), e);
  spdlog::info("goal {} {}{}", shortId(id), toString(state), msg.empty() ? "" : ": " + msg);
  if (which == current_ && id == currentId_) current_ = Which::kNone;
}

void NavigatorNode::apply(const Step& step, double now) {
  if (step.send) {
    if (auto r = targetPub_->publish(targetMsg(*step.send, step.target_stamp, params_.frame_id)); !r)
      spdlog::warn("goal_pose: {}", r.error());
  }
  if (step.end) end(current_, currentId_, step.end->first, step.end->second, now);
}

void NavigatorNode::sendFeedback(const Step& step, double now) {
  RobotView robot;
  {
    std::lock_guard l(latestMutex_);
    robot = robot_;
  }
  const auto pose = currentPose(robot, now, params_.frame_id);
  const auto elapsed = duration(now - navigation_.startedAt());
  const auto remaining = duration(step.time_remaining_s);
  if (current_ == Which::kToPose) {
    msgs::nav2_msgs::NavigateToPose_Feedback f;
    f.current_pose = pose;
    f.navigation_time = elapsed;
    f.estimated_time_remaining = remaining;
    f.distance_remaining = static_cast<float>(step.distance_remaining);
    (void)toPose_->publishFeedback(currentId_, f);
  } else if (current_ == Which::kThroughPoses) {
    msgs::nav2_msgs::NavigateThroughPoses_Feedback f;
    f.current_pose = pose;
    f.navigation_time = elapsed;
    f.estimated_time_remaining = remaining;
    f.distance_remaining = static_cast<float>(step.distance_remaining);
    f.number_of_poses_remaining = static_cast<std::int16_t>(step.poses_remaining);
    (void)throughPoses_->publishFeedback(currentId_, f);
  }
}

void NavigatorNode::wake() {
  {
    std::lock_guard l(wakeMutex_);
    woken_ = true;
  }
  wakeCv_.notify_one();
}

int NavigatorNode::run() {
  const auto period = std::chrono::duration<double>(1.0 / params_.rate_hz);
  auto next = std::chrono::steady_clock::now();
  while (!runtime::stopRequested()) {
    const double now = wallNow();
    std::vector<std::string> errors;
    auto a = toPose_->poll(now, errors);
    auto b = throughPoses_->poll(now, errors);
    for (const auto& e : errors) spdlog::warn("action reply dropped: {}", e);
    RobotView robot;
    PlannerView planner;
    {
      std::lock_guard l(latestMutex_);
      robot = robot_;
      planner = planner_;
    }
    auto cancelled = [&](Which which, const std::vector<GoalId>& ids) {
      for (const GoalId& id : ids) {
        if (which == current_ && id == currentId_ && navigation_.active()) {
          spdlog::info("goal {} canceling: bringing the robot to rest", shortId(id));
          apply(navigation_.cancel(now, robot), now);
        } else {
          end(which, id, GoalState::kCanceled, {}, now);
        }
      }
    };
    cancelled(Which::kToPose, a.canceling);
    cancelled(Which::kThroughPoses, b.canceling);
    for (auto& g : a.goals) {
      std::string bad;
      Pose p = poseOf(g.goal.pose, params_.frame_id, bad);
      startGoal(Which::kToPose, g.id, {p}, bad, now);
    }
    for (auto& g : b.goals) {
      std::string bad;
      std::vector<Pose> poses;
      for (std::size_t k = 0; k < g.goal.poses.size() && bad.empty(); ++k) {
        poses.push_back(poseOf(g.goal.poses[k], params_.frame_id, bad));
        if (!bad.empty()) bad = "pose " + std::to_string(k) + ": " + bad;
      }
      startGoal(Which::kThroughPoses, g.id, std::move(poses), bad, now);
    }
    if (current_ != Which::kNone && navigation_.active()) {
      const Step s = navigation_.step(now, planner, robot);
      if (!s.end && now - lastFeedback_ >= 1.0 / params_.feedback_hz) {
        sendFeedback(s, now);
        lastFeedback_ = now;
      }
      apply(s, now);
    }
    // The next tick, or at once when a request arrives (a goal is accepted within milliseconds).
    const auto tick = std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    const auto after = std::chrono::steady_clock::now();
    if (after >= next)
      next = std::max(next + tick, after);  // this pass was the tick (never catch up in bursts)
    std::unique_lock l(wakeMutex_);
    wakeCv_.wait_until(l, next, [this] { return woken_; });
    woken_ = false;
  }
  return 0;
}

}  // namespace dtrrt::navigator
