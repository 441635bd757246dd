// A hostile participant on the domain, for the rogue-publisher tests (tests/rogue): it sends one kind of
// malformed sample, ten times a second, to whichever node reads that topic.
//   rogue_publisher CASE [--seconds S] [--x X --y Y]   (--x/--y: where the robot is, for the trajectory
//   cases)
// CASE is one of the names printed by --list. It waits for --readers readers (1), sends, prints "SENT CASE N
// to M readers", exits 0.
//   rogue_publisher status [--seconds S]   listens to the four status topics for S s and prints, per node,
//   one
//                                          JSON line with its refusal counters (what the tests judge by)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/transport.hpp"

namespace {

using namespace std::chrono_literals;
namespace tr = dtrrt::transport;
namespace msgs = dtrrt::msgs;
using dtrrt::runtime::wallNow;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Where {
  double x = 0.0, y = 0.0;
};

template <msgs::Message T>
int sendRepeatedly(tr::Participant& p, const std::string& topic, const tr::QosSettings& qos, double seconds,
                   int readers, const std::function<T(int)>& make, const std::string& name) {
  auto pub = p.createPublisher<T>(topic, qos);
  if (!pub) return std::printf("FAIL %s\n", pub.error().c_str()), 1;
  // Every node that reads the topic, not only the first discovered: on a loaded machine the node under test
  // can be matched seconds after another reader, and samples sent before that never reach it.
  if (!pub.value()->waitForMatch(30s, readers)) {
    return std::printf("FAIL %d of %d readers of %s matched\n", pub.value()->matchedCount(), readers,
                       topic.c_str()),
           1;
  }
  std::this_thread::sleep_for(500ms);  // matched on the writer is not yet matched on the reader
  int sent = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (auto st = pub.value()->publish(make(sent)); !st)
      return std::printf("FAIL %s\n", st.error().c_str()), 1;
    ++sent;
    std::this_thread::sleep_for(100ms);
  }
  std::printf("SENT %s %d to %d readers\n", name.c_str(), sent, pub.value()->matchedCount());
  std::fflush(stdout);
  std::this_thread::sleep_for(1s);  // reliable samples delivered before the participant goes
  return 0;
}

msgs::nav_msgs::OccupancyGrid map(float resolution, std::uint32_t w, std::uint32_t h, std::size_t cells) {
  msgs::nav_msgs::OccupancyGrid m;
  m.header.frame_id = "map";
  m.header.stamp = wallNow();
  m.info.resolution = resolution;
  m.info.width = w;
  m.info.height = h;
  m.data.assign(cells, 0);
  return m;
}

msgs::map_msgs::OccupancyGridUpdate update(std::int32_t x, std::int32_t y, std::uint32_t w, std::uint32_t h) {
  msgs::map_msgs::OccupancyGridUpdate u;
  u.header.frame_id = "map";
  u.header.stamp = wallNow();
  u.x = x;
  u.y = y;
  u.width = w;
  u.height = h;
  u.data.assign(std::size_t{w} * h > 4096 ? 4096 : std::size_t{w} * h, 100);
  return u;
}

msgs::geometry_msgs::PoseStamped goal(double x, double y) {
  msgs::geometry_msgs::PoseStamped g;
  g.header.frame_id = "map";
  g.header.stamp = wallNow();
  g.pose.position.x = x;
  g.pose.position.y = y;
  return g;
}

msgs::nav_msgs::Odometry odom(double x, double y, const std::string& frame) {
  msgs::nav_msgs::Odometry o;
  o.header.frame_id = frame;
  o.header.stamp = wallNow();
  o.child_frame_id = "base_link";
  o.pose.pose.position.x = x;
  o.pose.pose.position.y = y;
  return o;
}

msgs::geometry_msgs::PoseWithCovarianceStamped pose(double x, double y) {
  msgs::geometry_msgs::PoseWithCovarianceStamped p;
  p.header.frame_id = "map";
  p.header.stamp = wallNow();
  p.pose.pose.position.x = x;
  p.pose.pose.position.y = y;
  return p;
}

msgs::sensor_msgs::LaserScan scan(std::size_t beams, float value) {
  msgs::sensor_msgs::LaserScan s;
  s.header.frame_id = "laser";
  s.header.stamp = wallNow();
  s.angle_min = -3.14159f;
  s.angle_max = 3.14159f;
  s.angle_increment = 6.28318f / 360.0f;  // says 360 beams, whatever the count
  s.range_min = 0.05f;
  s.range_max = 20.0f;
  s.ranges.assign(beams, value);
  return s;
}

// A trajectory starting at the robot, along x at speed v; `shape` spoils it.
msgs::dtrrt_msgs::Trajectory trajectory(const Where& at, double v, std::uint64_t id,
                                        const std::string& shape) {
  msgs::dtrrt_msgs::Trajectory t;
  t.header.frame_id = "map";
  t.header.stamp = wallNow();
  t.id = id;
  t.plan_id = 999;
  for (int k = 0; k < 30; ++k) {
    msgs::dtrrt_msgs::TrajectoryPoint p;
    p.t = 0.1 * k;
    p.x = at.x + v * p.t;
    p.y = at.y;
    p.v = v;
    t.points.push_back(p);
  }
  if (shape == "non_increasing") t.points[10].t = t.points[5].t;
  if (shape == "nan") t.points[3].x = kNaN;
  if (shape == "far") {
    for (auto& p : t.points) p.y += 5.0;
  }
  if (shape == "other_frame") t.header.frame_id = "odom";
  return t;
}

msgs::geometry_msgs::Twist twist(double v, double omega) {
  msgs::geometry_msgs::Twist t;
  t.linear.x = v;
  t.angular.z = omega;
  return t;
}

std::string json(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}

std::string refusalsJson(const std::vector<msgs::dtrrt_msgs::RefusalCount>& refusals) {
  std::string out = "[";
  for (const auto& r : refusals) {
    if (out.size() > 1) out += ", ";
    out += "{\"input\": " + json(r.input) + ", \"reason\": " + json(r.reason) +
           ", \"count\": " + std::to_string(r.count) + "}";
  }
  return out + "]";
}

// The latest status of each node, as one JSON line each.
int listenToStatuses(tr::Participant& p, double seconds) {
  std::mutex m;
  std::map<std::string, std::string> lines;
  auto keep = [&](const std::string& node, std::string line) {
    std::lock_guard lock(m);
    lines[node] = std::move(line);
  };
  auto planner = p.createSubscriber<msgs::dtrrt_msgs::PlannerStatus>(
      "planner_status", tr::QosProfile::kCommand, [&](const msgs::dtrrt_msgs::PlannerStatus& s) {
        keep("planner", "{\"node\": \"planner\", \"refused_inputs\": " + std::to_string(s.refused_inputs) +
                            ", \"refusals\": " + refusalsJson(s.refusals) + "}");
      });
  auto sim = p.createSubscriber<msgs::dtrrt_msgs::SimStatus>(
      "sim_status", tr::QosProfile::kSensor, [&](const msgs::dtrrt_msgs::SimStatus& s) {
        keep("sim", "{\"node\": \"sim\", \"collisions\": " + std::to_string(s.collisions) +
                        ", \"v\": " + std::to_string(s.v) + ", \"omega\": " + std::to_string(s.omega) +
                        ", \"distance\": " + std::to_string(s.distance_travelled) +
                        ", \"x\": " + std::to_string(s.x) + ", \"y\": " + std::to_string(s.y) +
                        ", \"refusals\": " + refusalsJson(s.refusals) + "}");
      });
  auto controller = p.createSubscriber<msgs::dtrrt_msgs::ControllerStatus>(
      "controller_status", tr::QosProfile::kSensor, [&](const msgs::dtrrt_msgs::ControllerStatus& s) {
        keep("controller", "{\"node\": \"controller\", \"mode\": " + std::to_string(s.mode) +
                               ", \"cmd_v\": " + std::to_string(s.cmd_v) +
                               ", \"refusals\": " + refusalsJson(s.refusals) + "}");
      });
  auto node = [&](const msgs::dtrrt_msgs::NodeStatus& s) {
    keep(s.node, "{\"node\": " + json(s.node) + ", \"refused_inputs\": " + std::to_string(s.refused_inputs) +
                     ", \"refusals\": " + refusalsJson(s.refusals) + "}");
  };
  auto mapping = p.createSubscriber<msgs::dtrrt_msgs::NodeStatus>(
      "mapping_status", tr::QosProfile::kSensor,
      std::function<void(const msgs::dtrrt_msgs::NodeStatus&)>(node));
  auto localization = p.createSubscriber<msgs::dtrrt_msgs::NodeStatus>(
      "localization_status", tr::QosProfile::kSensor,
      std::function<void(const msgs::dtrrt_msgs::NodeStatus&)>(node));
  if (!planner || !sim || !controller || !mapping || !localization)
    return std::printf("FAIL cannot subscribe\n"), 2;
  // Every half second, the latest of each, until the time is up or a stop is requested.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && !dtrrt::runtime::stopRequested()) {
    dtrrt::runtime::sleepUntil(std::chrono::steady_clock::now() + 500ms);
    std::lock_guard lock(m);
    for (const auto& [name, line] : lines) std::printf("STATUS %s\n", line.c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dtrrt::runtime::installStopSignals();
  CLI::App app{"rogue_publisher: one kind of malformed sample on the topic a node reads"};
  std::string name;
  double seconds = 3.0;
  int readers = 1;
  Where at;
  bool list = false;
  app.add_option("case", name, "What to send (see --list)");
  app.add_option("--seconds", seconds, "How long to send (s)");
  app.add_option("--readers", readers, "Send only once this many readers are matched")
      ->check(CLI::PositiveNumber);
  app.add_option("--x", at.x, "The robot's x, for trajectories that must start at it");
  app.add_option("--y", at.y, "The robot's y");
  app.add_flag("--list", list, "Print the cases and exit");
  tr::TransportOptions options;
  options.participant_name = "rogue";
  tr::addTransportOptions(app, options);
  CLI11_PARSE(app, argc, argv);

  using Q = tr::QosProfile;
  using Send = std::function<int(tr::Participant&)>;
  // What a writer must offer to match each reader: the profile, and for trajectories what the planner offers
  // (the robot's reader asks for a deadline and a liveliness lease).
  auto qosOf = [](Q profile, const char* topic) {
    tr::QosSettings q = tr::qos(profile);
    if (std::string(topic) == "trajectory") {
      q.deadline = std::chrono::seconds(1);
      q.liveliness_lease = std::chrono::milliseconds(500);
    }
    return q;
  };
  auto on = [&]<msgs::Message T>(const char* topic, Q profile, std::function<T(int)> make) {
    const tr::QosSettings qos = qosOf(profile, topic);
    return Send(
        [=](tr::Participant& p) { return sendRepeatedly<T>(p, topic, qos, seconds, readers, make, name); });
  };
  using Grid = msgs::nav_msgs::OccupancyGrid;
  using Update = msgs::map_msgs::OccupancyGridUpdate;
  using Goal = msgs::geometry_msgs::PoseStamped;
  using Odom = msgs::nav_msgs::Odometry;
  using Pose = msgs::geometry_msgs::PoseWithCovarianceStamped;
  using Scan = msgs::sensor_msgs::LaserScan;
  using Traj = msgs::dtrrt_msgs::Trajectory;
  using Twist = msgs::geometry_msgs::Twist;
  const std::map<std::string, Send> cases{
      {"map_nan_resolution", on.operator()<Grid>("map", Q::kMap, [](int) { return map(NAN, 10, 10, 100); })},
      {"map_zero_resolution",
       on.operator()<Grid>("map", Q::kMap, [](int) { return map(0.0f, 10, 10, 100); })},
      {"map_size_mismatch", on.operator()<Grid>("map", Q::kMap, [](int) { return map(0.05f, 10, 10, 99); })},
      {"map_huge_size",
       on.operator()<Grid>("map", Q::kMap, [](int) { return map(0.05f, 1u << 20, 1u << 20, 100); })},
      {"update_out_of_bounds",
       on.operator()<Update>("map_updates", Q::kMap, [](int) { return update(100000, 5, 4, 4); })},
      {"update_negative",
       on.operator()<Update>("map_updates", Q::kMap, [](int) { return update(-20, -20, 4, 4); })},
      {"goal_nan", on.operator()<Goal>("goal_pose", Q::kGoal, [](int) { return goal(kNaN, 1.0); })},
      {"goal_inf", on.operator()<Goal>("goal_pose", Q::kGoal, [](int) { return goal(1.0, kInf); })},
      {"goal_outside", on.operator()<Goal>("goal_pose", Q::kGoal, [](int) { return goal(1e6, 1e6); })},
      {"odom_nan", on.operator()<Odom>("odom", Q::kSensor, [](int) { return odom(kNaN, 0.0, "odom"); })},
      {"odom_jump",
       on.operator()<Odom>("odom", Q::kSensor, [at](int) { return odom(at.x + 100.0, at.y, "odom"); })},
      {"pose_nan", on.operator()<Pose>("pose", Q::kSensor, [](int) { return pose(kNaN, kNaN); })},
      {"pose_jump", on.operator()<Pose>("pose", Q::kSensor, [at](int) { return pose(at.x + 100.0, at.y); })},
      {"scan_nan", on.operator()<Scan>("scan", Q::kSensor, [](int) { return scan(360, NAN); })},
      {"scan_huge", on.operator()<Scan>("scan", Q::kSensor, [](int) { return scan(16384, 5.0f); })},
      {"trajectory_non_increasing",
       on.operator()<Traj>("trajectory", Q::kTrajectory,
                           [at](int k) { return trajectory(at, 0.5, 1000000 + k, "non_increasing"); })},
      {"trajectory_nan",
       on.operator()<Traj>("trajectory", Q::kTrajectory,
                           [at](int k) { return trajectory(at, 0.5, 2000000 + k, "nan"); })},
      {"trajectory_overspeed",
       on.operator()<Traj>("trajectory", Q::kTrajectory,
                           [at](int k) { return trajectory(at, 50.0, 3000000 + k, ""); })},
      {"trajectory_far",
       on.operator()<Traj>("trajectory", Q::kTrajectory,
                           [at](int k) { return trajectory(at, 0.5, 4000000 + k, "far"); })},
      {"trajectory_other_frame",
       on.operator()<Traj>("trajectory", Q::kTrajectory,
                           [at](int k) { return trajectory(at, 0.5, 6000000 + k, "other_frame"); })},
      {"cmd_vel_nan", on.operator()<Twist>("cmd_vel", Q::kCommand, [](int) { return twist(kNaN, 0.0); })},
      {"trajectory_second_planner",
       on.operator()<Traj>("trajectory", Q::kTrajectory,
                           [at](int k) { return trajectory(at, 0.3, 5000000 + k, ""); })},
  };
  if (name == "status") {
    auto participant = tr::Participant::create(options);
    if (!participant) return std::printf("FAIL %s\n", participant.error().c_str()), 2;
    return listenToStatuses(*participant.value(), seconds);
  }
  if (list || name.empty()) {
    for (const auto& [k, v] : cases) std::printf("%s\n", k.c_str());
    return list ? 0 : 2;
  }
  const auto it = cases.find(name);
  if (it == cases.end()) return std::printf("FAIL unknown case '%s' (--list)\n", name.c_str()), 2;
  auto participant = tr::Participant::create(options);
  if (!participant) return std::printf("FAIL %s\n", participant.error().c_str()), 2;
  return it->second(*participant.value());
}
