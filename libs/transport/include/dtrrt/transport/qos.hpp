// QoS by purpose. Start from qos(profile) and adjust fields when a node needs to.
//
// A profile names what a writer offers; readers created from a profile ask for no more than a ROS 2
// publisher of that kind of data offers (readerQos), so that rviz2, map_server, AMCL and robot drivers are
// heard with their default QoS. Only the trajectory keeps a deadline and a liveliness lease, because the
// onboard side brakes on them.
#pragma once

#include <chrono>
#include <optional>
#include <string_view>

namespace dtrrt::transport {

enum class QosProfile {
  kMap,         // reliable, transient-local, keep-last 1: late joiners get the last map
  kTrajectory,  // reliable, transient-local, keep-last 1, deadline 1 s, liveliness lease 1 s
  kSensor,      // best-effort, volatile, keep-last 5: odometry, pose, scan (ROS 2's sensor-data profile)
  kCommand,     // reliable, volatile, keep-last 10 (ROS 2's default profile)
  kGoal,        // reliable, transient-local, keep-last 1: a goal sent before the planner starts still arrives
};

enum class Reliability { kReliable, kBestEffort };
enum class Durability {
  kVolatile,
  kTransientLocal,
  // Readers only: matches volatile and transient-local writers alike, and gets the history of the
  // transient-local ones (two DDS readers, one of each kind; a sample heard by both is delivered once).
  kAny,
};

struct QosSettings {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int depth = 1;  // keep-last depth
  // A reader's deadline must be >= the writer's for the two to match (DDS request/offer rule).
  std::optional<std::chrono::nanoseconds> deadline;
  // Automatic liveliness lease; none = infinite, the DDS and ROS 2 default. A reader's lease must be >= the
  // writer's, so a reader with a finite lease never matches a ROS 2 publisher. A writer whose process dies
  // is reported not alive about one lease later.
  std::optional<std::chrono::nanoseconds> liveliness_lease;
};

inline constexpr std::chrono::milliseconds kDefaultTrajectoryDeadline{1000};
inline constexpr std::chrono::milliseconds kDefaultTrajectoryLease{1000};

// What a writer of this kind offers.
QosSettings qos(QosProfile profile);
// What a reader of this kind asks for: reliability and depth as qos(profile), transient-local becomes kAny,
// and no deadline or lease except on the trajectory.
QosSettings readerQos(QosProfile profile);
std::string_view toString(QosProfile profile);

}  // namespace dtrrt::transport
