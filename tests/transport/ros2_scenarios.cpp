// ROS 2 programs on both sides of the node set: publishers with the QoS that rviz2, map_server, AMCL and
// sensor drivers offer must be heard by readers created as the nodes create theirs, and readers with the QoS
// that `ros2 topic echo` asks for must hear the nodes' writers.
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "dtrrt/transport/ros2_qos.hpp"
#include "dtrrt/transport/transport.hpp"
#include "peer_scenarios.hpp"
#include "samples.hpp"

namespace dtrrt::testing {
namespace {

using namespace std::chrono_literals;
using transport::QosProfile;
using transport::QosSettings;
namespace ros2 = transport::ros2;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

// Which topics a run has heard so far.
class Heard {
 public:
  explicit Heard(std::vector<std::string> names) {
    for (auto& n : names) counts_[n] = 0;
  }
  void add(const std::string& name) {
    std::lock_guard l(m_);
    ++counts_[name];
  }
  bool all() {
    std::lock_guard l(m_);
    for (auto& [n, c] : counts_) {
      if (c == 0) return false;
    }
    return true;
  }
  std::string report() {
    std::lock_guard l(m_);
    std::string out;
    for (auto& [n, c] : counts_) out += n + "=" + std::to_string(c) + " ";
    return out;
  }

 private:
  std::mutex m_;
  std::map<std::string, int> counts_;
};

int waitHeard(Heard& heard, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!heard.all() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(20ms);
  const bool ok = heard.all();
  say(std::string(ok ? "OK " : "FAIL ") + "heard " + heard.report());
  return ok ? 0 : 1;
}

template <class T>
std::shared_ptr<void> listen(transport::Participant& p, const std::string& topic, const QosSettings& q,
                             Heard& heard, int& failures) {
  auto sub = p.createSubscriber<T>(topic, q, [&heard, topic](const T&) { heard.add(topic); });
  if (!sub) {
    say("FAIL " + sub.error());
    ++failures;
    return nullptr;
  }
  return std::shared_ptr<void>(std::move(sub.value()));
}

template <class T>
std::shared_ptr<transport::Publisher<T>> writer(transport::Participant& p, const std::string& topic,
                                                const QosSettings& q) {
  auto pub = p.createPublisher<T>(topic, q);
  if (!pub) {
    say("FAIL " + pub.error());
    return nullptr;
  }
  return std::shared_ptr<transport::Publisher<T>>(std::move(pub.value()));
}

}  // namespace

// ---- ros2in: ROS 2 publishers -> readers as the nodes make them (readerQos of each topic's profile)
int ros2In(const PeerArgs& a, transport::Participant& p) {
  using namespace msgs;
  if (a.role == "pub") {
    auto goal = writer<geometry_msgs::PoseStamped>(p, "goal_pose", ros2::defaultProfile());  // rviz2
    auto map = writer<nav_msgs::OccupancyGrid>(p, "map", ros2::latchedProfile());            // map_server
    auto vmap = writer<nav_msgs::OccupancyGrid>(p, "volatile_map", ros2::defaultProfile());  // cartographer
    auto amcl = writer<geometry_msgs::PoseWithCovarianceStamped>(p, "amcl_pose", ros2::latchedProfile());
    auto odom = writer<nav_msgs::Odometry>(p, "odom", ros2::sensorDataProfile());
    auto scan = writer<sensor_msgs::LaserScan>(p, "scan", ros2::sensorDataProfile());
    if (!goal || !map || !vmap || !amcl || !odom || !scan) return 1;
    // map_server publishes its map once, at start: only a transient-local reader can get it later.
    (void)map->publish(makeSample<nav_msgs::OccupancyGrid>(a.seed));
    say("PUBLISHED");
    for (;;) {
      (void)goal->publish(makeSample<geometry_msgs::PoseStamped>(a.seed));
      (void)vmap->publish(makeSample<nav_msgs::OccupancyGrid>(a.seed));
      (void)amcl->publish(makeSample<geometry_msgs::PoseWithCovarianceStamped>(a.seed));
      (void)odom->publish(makeSample<nav_msgs::Odometry>(a.seed));
      (void)scan->publish(makeSample<sensor_msgs::LaserScan>(a.seed));
      std::this_thread::sleep_for(100ms);
    }
  }
  Heard heard({"goal_pose", "map", "volatile_map", "amcl_pose", "odom", "scan"});
  int failures = 0;
  std::vector<std::shared_ptr<void>> keep{
      listen<geometry_msgs::PoseStamped>(p, "goal_pose", transport::readerQos(QosProfile::kGoal), heard,
                                         failures),
      listen<nav_msgs::OccupancyGrid>(p, "map", transport::readerQos(QosProfile::kMap), heard, failures),
      listen<nav_msgs::OccupancyGrid>(p, "volatile_map", transport::readerQos(QosProfile::kMap), heard,
                                      failures),
      listen<geometry_msgs::PoseWithCovarianceStamped>(
          p, "amcl_pose", transport::readerQos(QosProfile::kSensor), heard, failures),
      listen<nav_msgs::Odometry>(p, "odom", transport::readerQos(QosProfile::kSensor), heard, failures),
      listen<sensor_msgs::LaserScan>(p, "scan", transport::readerQos(QosProfile::kSensor), heard, failures)};
  if (failures > 0) return 1;
  say("READY");
  return waitHeard(heard, a.timeout_s - 2);
}

// ---- ros2out: writers as the nodes make them -> readers with the QoS `ros2 topic echo` and rviz2 use
int ros2Out(const PeerArgs& a, transport::Participant& p) {
  using namespace msgs;
  if (a.role == "pub") {
    auto map = writer<nav_msgs::OccupancyGrid>(p, "map", transport::qos(QosProfile::kMap));
    auto plan = writer<nav_msgs::Path>(p, "plan", transport::qos(QosProfile::kTrajectory));
    auto traj = writer<dtrrt_msgs::Trajectory>(p, "trajectory", transport::qos(QosProfile::kTrajectory));
    auto odom = writer<nav_msgs::Odometry>(p, "odom", transport::qos(QosProfile::kSensor));
    auto status =
        writer<dtrrt_msgs::PlannerStatus>(p, "planner_status", transport::qos(QosProfile::kCommand));
    if (!map || !plan || !traj || !odom || !status) return 1;
    say("PUBLISHED");
    for (;;) {
      (void)map->publish(makeSample<nav_msgs::OccupancyGrid>(a.seed));
      (void)plan->publish(makeSample<nav_msgs::Path>(a.seed));
      (void)traj->publish(makeSample<dtrrt_msgs::Trajectory>(a.seed));
      (void)odom->publish(makeSample<nav_msgs::Odometry>(a.seed));
      (void)status->publish(makeSample<dtrrt_msgs::PlannerStatus>(a.seed));
      std::this_thread::sleep_for(100ms);
    }
  }
  Heard heard({"map", "plan", "trajectory", "odom", "planner_status"});
  int failures = 0;
  // `ros2 topic echo` asks for the default profile, or sensor data where the publisher is best-effort.
  std::vector<std::shared_ptr<void>> keep{
      listen<nav_msgs::OccupancyGrid>(p, "map", ros2::defaultProfile(), heard, failures),
      listen<nav_msgs::Path>(p, "plan", ros2::defaultProfile(), heard, failures),
      listen<dtrrt_msgs::Trajectory>(p, "trajectory", ros2::defaultProfile(), heard, failures),
      listen<nav_msgs::Odometry>(p, "odom", ros2::sensorDataProfile(), heard, failures),
      listen<dtrrt_msgs::PlannerStatus>(p, "planner_status", ros2::defaultProfile(), heard, failures)};
  if (failures > 0) return 1;
  say("READY");
  return waitHeard(heard, a.timeout_s - 2);
}

}  // namespace dtrrt::testing
