// The navigator process: Nav2's navigate_to_pose and navigate_through_poses actions in front of the planner.
// It owns the goals (accept, preempt, cancel, results), gives the planner one target at a time on goal_pose,
// and judges the goals on planner_status and controller_status. The planner keeps taking plain goals.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include "action_server.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/transport/transport.hpp"
#include "navigation.hpp"
#include "navigator_params.hpp"

namespace dtrrt::navigator {

class NavigatorNode {
 public:
  static Expected<std::unique_ptr<NavigatorNode>> create(const NavigatorParams& params,
                                                         const transport::TransportOptions& transport);
  int run();

 private:
  enum class Which { kNone, kToPose, kThroughPoses };
  explicit NavigatorNode(const NavigatorParams& p) : params_(p), navigation_(p.navigation) {}

  void startGoal(Which which, const GoalId& id, std::vector<Pose> poses, const std::string& bad, double now);
  void apply(const Step& step, double now);
  void end(Which which, const GoalId& id, GoalState state, Outcome outcome, double now);
  void sendFeedback(const Step& step, double now);

  NavigatorParams params_;
  Navigation navigation_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<ActionServer<NavigateToPoseTypes>> toPose_;
  std::unique_ptr<ActionServer<NavigateThroughPosesTypes>> throughPoses_;
  std::unique_ptr<transport::Publisher<msgs::geometry_msgs::PoseStamped>> targetPub_;
  std::unique_ptr<transport::Subscriber<msgs::dtrrt_msgs::PlannerStatus>> plannerSub_;
  std::unique_ptr<transport::Subscriber<msgs::dtrrt_msgs::ControllerStatus>> controllerSub_;

  void wake();

  std::mutex wakeMutex_;
  std::condition_variable wakeCv_;
  bool woken_ = false;
  std::mutex latestMutex_;
  PlannerView planner_;
  RobotView robot_;

  Which current_ = Which::kNone;
  GoalId currentId_{};
  double lastFeedback_ = 0.0;
};

}  // namespace dtrrt::navigator
