// A ROS 2 action client as rclcpp's is built (nav2_msgs' .action files, rcl_action's names and QoS, and
// rmw_fastrtps' request-reply matching), independent of the navigator's code: the tests drive the navigator
// through it as rviz2's Nav2 panel and nav2_simple_commander do.
//   action_client to X Y [--frame F] [--cancel-after S] [--timeout-s S] [--orientation-zero] [--nan]
//   action_client through X,Y X,Y ... [--cancel-after S] [--timeout-s S]
// It prints one line per fact: READY, ACCEPTED <ms from send>, FEEDBACK <distance_remaining>
// <poses_remaining>, CANCEL <return_code> <goals>, RESULT <status> <error_code> <error_msg>, and exits 0 once
// it has a result (1 when it has none within the timeout).
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/service.hpp"
#include "dtrrt/transport/transport.hpp"

namespace {

using namespace std::chrono_literals;
namespace tr = dtrrt::transport;
namespace msgs = dtrrt::msgs;
namespace nav2 = msgs::nav2_msgs;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

msgs::geometry_msgs::PoseStamped pose(double x, double y, const std::string& frame, bool zero_q) {
  msgs::geometry_msgs::PoseStamped p;
  p.header.frame_id = frame;  // stamp 0, as the rviz2 panel sends it
  p.pose.position.x = x;
  p.pose.position.y = y;
  p.pose.orientation.w = zero_q ? 0.0 : 1.0;
  return p;
}

// rclcpp: a random UUID per goal.
std::array<std::uint8_t, 16> randomUuid() {
  std::random_device rd;
  std::array<std::uint8_t, 16> u{};
  for (auto& b : u) b = static_cast<std::uint8_t>(rd());
  return u;
}

struct Outcome {
  std::mutex m;
  bool accepted_known = false;
  bool accepted = false;
  bool result = false;
  std::int8_t status = 0;
  std::uint16_t code = 0;
  std::string msg;
  std::int64_t goal_seq = -1, result_seq = -1, cancel_seq = -1;
};

// Both actions share their shape; A names the types.
template <class Goal, class SendReq, class SendRep, class ResReq, class ResRep, class FbMsg>
int drive(tr::Participant& p, const std::string& action, const Goal& goal, double cancel_after,
          double timeout_s) {
  Outcome out;
  const std::string base = action + "/_action/";
  auto send = tr::ServiceClient<SendReq, SendRep>::create(p, base + "send_goal",
                                                          [&](const SendRep& r, std::int64_t seq) {
                                                            std::lock_guard l(out.m);
                                                            if (seq != out.goal_seq) return;
                                                            out.accepted_known = true;
                                                            out.accepted = r.accepted;
                                                          });
  auto result = tr::ServiceClient<ResReq, ResRep>::create(p, base + "get_result",
                                                          [&](const ResRep& r, std::int64_t seq) {
                                                            std::lock_guard l(out.m);
                                                            if (seq != out.result_seq) return;
                                                            out.result = true;
                                                            out.status = r.status;
                                                            out.code = r.result.error_code;
                                                            out.msg = r.result.error_msg;
                                                          });
  auto cancel = tr::
      ServiceClient<msgs::action_msgs::CancelGoal_Request, msgs::action_msgs::CancelGoal_Response>::create(
          p, base + "cancel_goal", [&](const msgs::action_msgs::CancelGoal_Response& r, std::int64_t seq) {
            std::lock_guard l(out.m);
            if (seq != out.cancel_seq) return;
            say("CANCEL " + std::to_string(r.return_code) + " " + std::to_string(r.goals_canceling.size()));
          });
  if (!send || !result || !cancel) {
    say("FAIL " + (!send ? send.error() : !result ? result.error() : cancel.error()));
    return 1;
  }
  const auto uuid = randomUuid();
  auto feedback =
      p.createSubscriber<FbMsg>(base + "feedback", tr::qos(tr::QosProfile::kCommand),
                                std::function<void(const FbMsg&)>([&](const FbMsg& f) {
                                  if (f.goal_id.uuid != uuid) return;  // clients filter by goal id
                                  std::string extra;
                                  if constexpr (requires { f.feedback.number_of_poses_remaining; })
                                    extra = " " + std::to_string(f.feedback.number_of_poses_remaining);
                                  say("FEEDBACK " + std::to_string(f.feedback.distance_remaining) + extra);
                                }));
  if (!feedback) return say("FAIL " + feedback.error()), 1;
  // rclcpp's wait_for_action_server: every service and both topics matched.
  if (!send.value()->waitForServer(20s) || !result.value()->waitForServer(20s) ||
      !cancel.value()->waitForServer(20s))
    return say("FAIL no action server on " + action), 1;
  say("READY");
  SendReq req;
  req.goal_id.uuid = uuid;
  req.goal = goal;
  const double sent_at = seconds();
  {
    std::lock_guard l(out.m);
    auto seq = send.value()->call(req);
    if (!seq) return say("FAIL " + seq.error()), 1;
    out.goal_seq = *seq;
  }
  while (seconds() - sent_at < 10.0) {
    {
      std::lock_guard l(out.m);
      if (out.accepted_known) break;
    }
    std::this_thread::sleep_for(2ms);
  }
  {
    std::lock_guard l(out.m);
    if (!out.accepted_known) return say("FAIL no reply to send_goal within 10 s"), 1;
    if (!out.accepted) return say("REJECTED"), 0;
    say("ACCEPTED " + std::to_string(static_cast<int>((seconds() - sent_at) * 1000.0)));
    ResReq rr;
    rr.goal_id.uuid = uuid;
    auto seq = result.value()->call(rr);  // right after acceptance, as rclcpp does
    if (!seq) return say("FAIL " + seq.error()), 1;
    out.result_seq = *seq;
  }
  bool cancelled = false;
  while (seconds() - sent_at < timeout_s && !dtrrt::runtime::stopRequested()) {
    {
      std::lock_guard l(out.m);
      if (out.result) {
        say("ENDED " + std::to_string(static_cast<int>((seconds() - sent_at) * 1000.0)));
        say("RESULT " + std::to_string(out.status) + " " + std::to_string(out.code) + " " + out.msg);
        return 0;
      }
      if (cancel_after >= 0.0 && !cancelled && seconds() - sent_at > cancel_after) {
        msgs::action_msgs::CancelGoal_Request c;
        c.goal_info.goal_id.uuid = uuid;
        auto s = cancel.value()->call(c);
        if (!s) return say("FAIL " + s.error()), 1;
        out.cancel_seq = *s;
        cancelled = true;
        say("CANCELING " + std::to_string(static_cast<int>((seconds() - sent_at) * 1000.0)));
      }
    }
    std::this_thread::sleep_for(5ms);
  }
  say("FAIL no result within " + std::to_string(timeout_s) + " s");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  dtrrt::runtime::installStopSignals();
  CLI::App app{"action_client: a ROS 2-style client of navigate_to_pose and navigate_through_poses"};
  std::string mode;
  std::vector<std::string> where;
  std::string frame = "map";
  double cancel_after = -1.0, timeout_s = 120.0;
  bool zero_q = false, nan = false;
  app.add_option("mode", mode, "to (NavigateToPose) or through (NavigateThroughPoses)")
      ->required()
      ->check(CLI::IsMember({"to", "through"}));
  app.add_option("where", where, "to: X Y; through: X,Y ...")->required();
  app.add_option("--frame", frame, "The goal's frame_id");
  app.add_option("--cancel-after", cancel_after, "Cancel the goal this long after sending it (s)");
  app.add_option("--timeout-s", timeout_s, "Give up without a result after this long (s)");
  app.add_flag("--orientation-zero", zero_q, "Send a zero quaternion");
  app.add_flag("--nan", nan, "Send a NaN x");
  tr::TransportOptions options;
  options.participant_name = "action_client";
  tr::addTransportOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  auto p = tr::Participant::create(options);
  if (!p) return say("FAIL " + p.error()), 1;
  try {
    if (mode == "to") {
      if (where.size() != 2) return say("FAIL to needs X Y"), 1;
      nav2::NavigateToPose_Goal g;
      g.pose = pose(nan ? std::numeric_limits<double>::quiet_NaN() : std::stod(where[0]), std::stod(where[1]),
                    frame, zero_q);
      return drive<nav2::NavigateToPose_Goal, nav2::NavigateToPose_SendGoal_Request,
                   nav2::NavigateToPose_SendGoal_Response, nav2::NavigateToPose_GetResult_Request,
                   nav2::NavigateToPose_GetResult_Response, nav2::NavigateToPose_FeedbackMessage>(
          *p.value(), "navigate_to_pose", g, cancel_after, timeout_s);
    }
    nav2::NavigateThroughPoses_Goal g;
    for (const auto& w : where) {
      const auto comma = w.find(',');
      if (comma == std::string::npos) return say("FAIL through needs X,Y poses"), 1;
      g.poses.push_back(pose(std::stod(w.substr(0, comma)), std::stod(w.substr(comma + 1)), frame, zero_q));
    }
    return drive<nav2::NavigateThroughPoses_Goal, nav2::NavigateThroughPoses_SendGoal_Request,
                 nav2::NavigateThroughPoses_SendGoal_Response, nav2::NavigateThroughPoses_GetResult_Request,
                 nav2::NavigateThroughPoses_GetResult_Response, nav2::NavigateThroughPoses_FeedbackMessage>(
        *p.value(), "navigate_through_poses", g, cancel_after, timeout_s);
  } catch (const std::exception& e) {
    return say(std::string("FAIL ") + e.what()), 1;
  }
}
