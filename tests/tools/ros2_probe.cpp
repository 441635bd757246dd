// An outsider on the domain, for the integration tests: it publishes what rviz2, a robot driver or a
// careless user would, with ROS 2's QoS, and nothing of the node set's own code but the transport.
//   ros2_probe goal --x X --y Y [--qx --qy --qz --qw] [--frame map]    rviz2's 2D Goal Pose (default QoS)
//   ros2_probe odom-jump --dx 100 [--readers N]                          odometry 100 m away (3 samples)
//   ros2_probe cmd-vel [--topic T] [--stamped] [--timeout S]         a base's cmd_vel reader (default QoS)
//   ros2_probe tf --timeout 10     listens to tf and tf_static as rviz2's tf2 listener does, prints each
//                                  parent -> child once with its translation, exits 0 after the timeout
// It waits until a reader has matched (and a little more: matched on the writer is not matched on the
// reader), publishes, prints "SENT", lingers so that reliable samples are delivered, and exits 0.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/ros2_qos.hpp"
#include "dtrrt/transport/transport.hpp"

namespace {

using namespace std::chrono_literals;
namespace tr = dtrrt::transport;
namespace msgs = dtrrt::msgs;

template <class Pub>
bool matched(Pub& pub) {
  if (!pub.waitForMatch(15s)) {
    std::printf("FAIL no reader matched %s\n", pub.topic().c_str());
    return false;
  }
  std::this_thread::sleep_for(700ms);
  return true;
}

int sendGoal(tr::Participant& p, double x, double y, double qx, double qy, double qz, double qw,
             const std::string& frame, int repeat) {
  auto pub = p.createPublisher<msgs::geometry_msgs::PoseStamped>("goal_pose", tr::ros2::defaultProfile());
  if (!pub) return std::printf("FAIL %s\n", pub.error().c_str()), 1;
  if (!matched(*pub.value())) return 1;
  msgs::geometry_msgs::PoseStamped goal;
  goal.header.frame_id = frame;
  goal.pose.position.x = x;
  goal.pose.position.y = y;
  goal.pose.orientation = {qx, qy, qz, qw};
  for (int k = 0; k < repeat; ++k) {
    goal.header.stamp = dtrrt::runtime::wallNow();
    if (auto st = pub.value()->publish(goal); !st) return std::printf("FAIL %s\n", st.error().c_str()), 1;
    std::this_thread::sleep_for(100ms);
  }
  std::printf("SENT goal (%g, %g) q=(%g, %g, %g, %g) x%d\n", x, y, qx, qy, qz, qw, repeat);
  std::fflush(stdout);
  std::this_thread::sleep_for(1s);
  return 0;
}

// A base's cmd_vel reader: ros2_control's diff_drive_controller subscribes with SystemDefaultsQoS, reliable
// on rmw_cyclonedds and best effort on rmw_fastrtps (ROS2-INTERFACES 1.3); this takes the reliable one, which
// only a reliable writer matches. Prints each command and a summary; exit 0 when commands came.
template <class T>
int listenCmdVel(tr::Participant& p, const std::string& topic, double timeoutS) {
  std::mutex m;
  std::vector<std::pair<double, T>> heard;
  tr::QosSettings qos = tr::ros2::defaultProfile();
  qos.depth = 1;  // diff_drive_controller's SystemDefaultsQoS and Nav2's QoS(1) keep one
  auto sub = p.createSubscriber<T>(topic, qos, [&](const T& msg) {
    std::lock_guard lock(m);
    heard.emplace_back(dtrrt::runtime::wallSeconds(), msg);
  });
  if (!sub) return std::printf("FAIL %s\n", sub.error().c_str()), 1;
  std::this_thread::sleep_for(std::chrono::duration<double>(timeoutS));
  std::lock_guard lock(m);
  double maxV = 0.0, maxAge = 0.0;
  std::string frame;
  for (const auto& [t, msg] : heard) {
    const msgs::geometry_msgs::Twist* tw = nullptr;
    if constexpr (std::is_same_v<T, msgs::geometry_msgs::TwistStamped>) {
      tw = &msg.twist;
      maxAge = std::max(maxAge, t - dtrrt::runtime::toSeconds(msg.header.stamp));
      frame = msg.header.frame_id;
    } else {
      tw = &msg;
    }
    maxV = std::max(maxV, std::abs(tw->linear.x));
  }
  const double span = heard.size() > 1 ? heard.back().first - heard.front().first : 0.0;
  std::printf("CMD_VEL %zu commands in %.2f s (%.1f Hz), max |v| %.3f m/s, max age %.4f s, frame '%s'\n",
              heard.size(), span, span > 0.0 ? (heard.size() - 1) / span : 0.0, maxV, maxAge, frame.c_str());
  return heard.empty() ? 1 : 0;
}

int odomJump(tr::Participant& p, double dx, int readers) {
  std::mutex m;
  std::optional<msgs::nav_msgs::Odometry> last;
  auto sub = p.createSubscriber<msgs::nav_msgs::Odometry>("odom", tr::ros2::sensorDataProfile(),
                                                          [&](const msgs::nav_msgs::Odometry& o) {
                                                            std::lock_guard l(m);
                                                            last = o;
                                                          });
  auto pub = p.createPublisher<msgs::nav_msgs::Odometry>("odom", tr::ros2::sensorDataProfile());
  if (!sub || !pub) return std::printf("FAIL cannot create the odometry endpoints\n"), 1;
  // Our own reader matches our writer too: wait for the nodes' readers beside it.
  if (!pub.value()->waitForMatch(15s, 1 + readers)) {
    return std::printf("FAIL %d of %d odometry readers matched\n", pub.value()->matchedCount() - 1, readers),
           1;
  }
  if (!matched(*pub.value())) return 1;
  for (int k = 0; k < 100; ++k) {
    {
      std::lock_guard l(m);
      if (last) break;
    }
    std::this_thread::sleep_for(50ms);
  }
  std::optional<msgs::nav_msgs::Odometry> from;
  {
    // Not held while publishing: our own reader hears our writer, on this very thread.
    std::lock_guard l(m);
    from = last;
  }
  if (!from) return std::printf("FAIL heard no odometry to jump from\n"), 1;
  msgs::nav_msgs::Odometry jump = *from;
  jump.pose.pose.position.x += dx;
  // Three samples, 50 ms apart: the topic is best effort. Each is refused alike, against the robot's own.
  for (int k = 0; k < 3; ++k) {
    jump.header.stamp = dtrrt::runtime::wallNow();
    if (auto st = pub.value()->publish(jump); !st) return std::printf("FAIL %s\n", st.error().c_str()), 1;
    std::this_thread::sleep_for(50ms);
  }
  std::printf("SENT odometry %g m away\n", dx);
  std::fflush(stdout);
  std::this_thread::sleep_for(500ms);
  return 0;
}

int listenTf(tr::Participant& p, double timeoutS) {
  std::mutex m;
  std::set<std::string> seen;
  auto print = [&](const msgs::tf2_msgs::TFMessage& msg, const char* topic) {
    std::lock_guard l(m);
    for (const auto& t : msg.transforms) {
      const std::string edge = t.header.frame_id + " -> " + t.child_frame_id;
      if (!seen.insert(std::string(topic) + " " + edge).second) continue;
      const auto& v = t.transform.translation;
      const auto& q = t.transform.rotation;
      std::printf("TF %s %s %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n", topic, edge.c_str(), v.x, v.y, v.z, q.x,
                  q.y, q.z, q.w);
      std::fflush(stdout);
    }
  };
  // tf2_ros::TransformListener: tf with the default profile (depth 100), tf_static latched.
  tr::QosSettings dynamicQos = tr::ros2::defaultProfile();
  dynamicQos.depth = 100;
  auto dyn = p.createSubscriber<msgs::tf2_msgs::TFMessage>(
      "tf", dynamicQos, [&](const msgs::tf2_msgs::TFMessage& msg) { print(msg, "tf"); });
  auto fixed = p.createSubscriber<msgs::tf2_msgs::TFMessage>(
      "tf_static", tr::ros2::latchedProfile(),
      [&](const msgs::tf2_msgs::TFMessage& msg) { print(msg, "tf_static"); });
  if (!dyn || !fixed) return std::printf("FAIL cannot subscribe to tf\n"), 1;
  std::this_thread::sleep_for(std::chrono::duration<double>(timeoutS));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ros2_probe: publish as a ROS 2 program would"};
  tr::TransportOptions dds;
  tr::addTransportOptions(app, dds);
  app.require_subcommand(1);
  double x = 0, y = 0, qx = 0, qy = 0, qz = 0, qw = 1, dx = 100;
  int repeat = 1;
  std::string frame = "map";
  auto* goal = app.add_subcommand("goal", "publish a goal_pose as rviz2 does");
  goal->add_option("--x", x)->required();
  goal->add_option("--y", y)->required();
  goal->add_option("--qx", qx);
  goal->add_option("--qy", qy);
  goal->add_option("--qz", qz);
  goal->add_option("--qw", qw);
  goal->add_option("--frame", frame);
  goal->add_option("--repeat", repeat, "samples, 100 ms apart");
  auto* jump = app.add_subcommand("odom-jump", "publish one odometry sample far from the robot");
  double tfTimeout = 10.0;
  auto* tf = app.add_subcommand("tf", "listen to tf and tf_static as rviz2 does");
  auto* cmd = app.add_subcommand("cmd-vel", "read cmd_vel as a ROS 2 base does (default QoS, depth 1)");
  std::string cmdTopic = "cmd_vel";
  bool stamped = false;
  double cmdTimeout = 5.0;
  cmd->add_option("--topic", cmdTopic);
  cmd->add_flag("--stamped", stamped, "geometry_msgs/TwistStamped (ros2_control on Jazzy) instead of Twist");
  cmd->add_option("--timeout", cmdTimeout, "listen this long (s)");
  cmd->fallthrough();
  tf->add_option("--timeout", tfTimeout);
  tf->fallthrough();
  jump->add_option("--dx", dx);
  int readers = 1;
  jump->add_option("--readers", readers, "wait until this many odometry readers (nodes) have matched");
  goal->fallthrough();  // the transport flags may follow the subcommand's own
  jump->fallthrough();
  CLI11_PARSE(app, argc, argv);
  auto participant = tr::Participant::create(dds);
  if (!participant) return std::printf("FAIL %s\n", participant.error().c_str()), 1;
  if (*goal) return sendGoal(*participant.value(), x, y, qx, qy, qz, qw, frame, repeat);
  if (*tf) return listenTf(*participant.value(), tfTimeout);
  if (*cmd) {
    return stamped
               ? listenCmdVel<msgs::geometry_msgs::TwistStamped>(*participant.value(), cmdTopic, cmdTimeout)
               : listenCmdVel<msgs::geometry_msgs::Twist>(*participant.value(), cmdTopic, cmdTimeout);
  }
  return odomJump(*participant.value(), dx, readers);
}
