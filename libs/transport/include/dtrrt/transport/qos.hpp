// QoS by purpose. Start from qos(profile) and adjust fields when a node needs to.
#pragma once

#include <chrono>
#include <optional>
#include <string_view>

namespace dtrrt::transport {

enum class QosProfile {
  kMap,         // reliable, transient-local, keep-last 1: late joiners get the last map
  kTrajectory,  // reliable, transient-local, keep-last 1, deadline 1 s
  kSensor,      // best-effort, volatile, keep-last 5: odometry, pose, scan
  kCommand,     // reliable, volatile, keep-last 10
  kGoal,        // reliable, transient-local, keep-last 1: a goal sent before the planner starts still arrives
};

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };

struct QosSettings {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int depth = 1;  // keep-last depth
  // A reader's deadline must be >= the writer's for the two to match (DDS request/offer rule).
  std::optional<std::chrono::nanoseconds> deadline;
  // Automatic liveliness lease. A reader's lease must be >= the writer's. A writer whose process dies is
  // reported not alive about one lease later.
  std::chrono::nanoseconds liveliness_lease = std::chrono::milliseconds(1000);
};

inline constexpr std::chrono::milliseconds kDefaultTrajectoryDeadline{1000};

QosSettings qos(QosProfile profile);
std::string_view toString(QosProfile profile);

}  // namespace dtrrt::transport
