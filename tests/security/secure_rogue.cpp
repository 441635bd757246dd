// A participant that tries to command the robot, for the security tests; with a permitted identity it is the
// control that shows the same samples do move the robot.
//   secure_rogue goal --x X --y Y [--for-s S]            goal_pose every 200 ms (the mission's QoS)
//   secure_rogue trajectory --x X --y Y [--theta T] [--for-s S]
//                 a trajectory the robot at (X, Y, T) could follow: straight ahead, 0.3 m/s after 1 s at
//                 0.3 m/s^2, sent every 100 ms and stamped when sent, with the planner's QoS
//   secure_rogue ping [--for-s S]
//                 a PoseStamped on sec_ping every 100 ms until it hears another participant's, for the
//                 same-vendor pair tests and tests/security/cross_vendor.py
// Lines: "GUID <hex>" first; then "REFUSED <why>" (exit 4) when its own participant refuses the writer, or
// "SENT <n> matched <k>" (exit 0); ping prints "HEARD <ms> ms" (exit 0) or "NOT HEARD" (exit 1). Add the
// transport flags (--dds, --domain, --namespace, --secure, --secure-identity) after the subcommand.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/transport.hpp"

namespace {

using namespace std::chrono_literals;
namespace tr = dtrrt::transport;
namespace msgs = dtrrt::msgs;
using Clock = std::chrono::steady_clock;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

// Sends `make()` every `period` for `forS` seconds and reports how many, and the most readers matched.
template <class T, class Make>
int sendFor(tr::Participant& p, const char* topic, const tr::QosSettings& qos, double forS,
            std::chrono::milliseconds period, Make make) {
  auto pub = p.createPublisher<T>(topic, qos);
  if (!pub) {
    say("REFUSED " + pub.error());
    return 4;
  }
  int sent = 0;
  int matched = 0;
  const Clock::time_point end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(forS));
  while (Clock::now() < end) {
    if (auto st = pub.value()->publish(make()); st) ++sent;
    matched = std::max(matched, pub.value()->matchedCount());
    std::this_thread::sleep_for(period);
  }
  say("SENT " + std::to_string(sent) + " matched " + std::to_string(matched));
  return 0;
}

msgs::dtrrt_msgs::Trajectory straightAhead(double x, double y, double theta, double t0, std::uint64_t id) {
  constexpr double kAccel = 0.3, kSpeed = 0.3, kDuration = 8.0, kStep = 0.1;
  const double now = dtrrt::runtime::toSeconds(dtrrt::runtime::wallNow());
  msgs::dtrrt_msgs::Trajectory traj;
  traj.header.stamp = dtrrt::runtime::toStamp(now);
  traj.header.frame_id = "map";
  traj.id = id;
  traj.plan_id = 1;
  // One timeline from t0, whenever it is sent: point times are relative to this sample's stamp.
  for (double t = 0.0; t <= kDuration + 1e-9; t += kStep) {
    const double v = std::min(kSpeed, kAccel * t);
    const double tAccel = kSpeed / kAccel;
    const double s =
        t < tAccel ? 0.5 * kAccel * t * t : 0.5 * kAccel * tAccel * tAccel + kSpeed * (t - tAccel);
    msgs::dtrrt_msgs::TrajectoryPoint p;
    p.t = t0 + t - now;
    p.x = x + s * std::cos(theta);
    p.y = y + s * std::sin(theta);
    p.theta = theta;
    p.v = v;
    p.omega = 0.0;
    traj.points.push_back(p);
  }
  return traj;
}

int ping(tr::Participant& p, double forS) {
  const std::string me = p.guid();
  std::atomic<double> heardMs{-1.0};
  const auto start = Clock::now();
  auto sub = p.createSubscriber<msgs::geometry_msgs::PoseStamped>(
      "sec_ping", tr::QosProfile::kCommand, [&](const msgs::geometry_msgs::PoseStamped& m) {
        if (m.header.frame_id == me || heardMs.load() >= 0) return;
        heardMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      });
  auto pub = p.createPublisher<msgs::geometry_msgs::PoseStamped>("sec_ping", tr::QosProfile::kCommand);
  if (!sub || !pub) {
    say("REFUSED " + (sub ? std::string() : sub.error() + " ") + (pub ? std::string() : pub.error()));
    return 4;
  }
  msgs::geometry_msgs::PoseStamped m;
  m.header.frame_id = me;
  // Keeps sending a while after hearing the other side, so that it hears this one too.
  Clock::time_point until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(forS));
  bool extended = false;
  while (Clock::now() < until) {
    m.header.stamp = dtrrt::runtime::wallNow();
    (void)pub.value()->publish(m);
    if (heardMs.load() >= 0 && !extended) {
      until = std::min(until, Clock::now() + 2s);
      extended = true;
    }
    std::this_thread::sleep_for(100ms);
  }
  if (heardMs.load() < 0) {
    say("NOT HEARD matched " + std::to_string(pub.value()->matchedCount()));
    return 1;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "HEARD %.0f ms", heardMs.load());
  say(buf);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"secure_rogue: try to command the robot, for the security tests"};
  tr::TransportOptions dds;
  dds.participant_name = "secure_rogue";
  tr::addTransportOptions(app, dds);
  app.require_subcommand(1);
  double x = 0, y = 0, theta = 0, forS = 6.0;
  auto* goal = app.add_subcommand("goal", "publish goal_pose");
  goal->add_option("--x", x)->required();
  goal->add_option("--y", y)->required();
  auto* traj = app.add_subcommand("trajectory", "publish a trajectory the robot could follow");
  traj->add_option("--x", x)->required();
  traj->add_option("--y", y)->required();
  traj->add_option("--theta", theta);
  auto* pingCmd = app.add_subcommand("ping", "exchange sec_ping samples with another participant");
  for (auto* sub : {goal, traj, pingCmd}) {
    sub->add_option("--for-s", forS, "how long to send");
    sub->fallthrough();  // the transport flags may follow the subcommand's own
  }
  CLI11_PARSE(app, argc, argv);
  // Whatever DDS does (a teardown that hangs included), the process is gone in time.
  std::thread([limit = forS + 30.0] {
    std::this_thread::sleep_for(std::chrono::duration<double>(limit));
    say("FAIL watchdog");
    std::_Exit(3);
  }).detach();
  auto participant = tr::Participant::create(dds);
  if (!participant) {
    say("FAIL " + participant.error());
    std::_Exit(2);
  }
  auto& p = *participant.value();
  say("GUID " + p.guid());
  int rc = 0;
  if (*goal) {
    rc = sendFor<msgs::geometry_msgs::PoseStamped>(p, "goal_pose", tr::qos(tr::QosProfile::kGoal), forS,
                                                   200ms, [&] {
                                                     msgs::geometry_msgs::PoseStamped g;
                                                     g.header.stamp = dtrrt::runtime::wallNow();
                                                     g.header.frame_id = "map";
                                                     g.pose.position.x = x;
                                                     g.pose.position.y = y;
                                                     g.pose.orientation.w = 1.0;
                                                     return g;
                                                   });
  } else if (*traj) {
    const double t0 = dtrrt::runtime::toSeconds(dtrrt::runtime::wallNow());
    std::uint64_t id = 0;
    // The planner's writer QoS, with its lease (0.5 s) or shorter: the simulator's reader asks for 0.5 s.
    tr::QosSettings qos = tr::qos(tr::QosProfile::kTrajectory);
    qos.liveliness_lease = std::chrono::milliseconds(250);
    rc = sendFor<msgs::dtrrt_msgs::Trajectory>(p, "trajectory", qos, forS, 100ms,
                                               [&] { return straightAhead(x, y, theta, t0, ++id); });
  } else {
    rc = ping(p, forS);
  }
  std::_Exit(rc);  // skip DDS teardown: the tests judge what was sent and heard
}
