#include "dtrrt/transport/qos.hpp"

namespace dtrrt::transport {

QosSettings qos(QosProfile profile) {
  QosSettings q;
  switch (profile) {
    case QosProfile::kMap:
      q.durability = Durability::kTransientLocal;
      break;
    case QosProfile::kTrajectory:
      q.durability = Durability::kTransientLocal;
      q.deadline = kDefaultTrajectoryDeadline;
      q.liveliness_lease = kDefaultTrajectoryLease;
      break;
    case QosProfile::kSensor:
      q.reliability = Reliability::kBestEffort;
      q.depth = 5;
      break;
    case QosProfile::kCommand:
      q.depth = 10;
      break;
    case QosProfile::kGoal:
      q.durability = Durability::kTransientLocal;
      break;
  }
  return q;
}

QosSettings readerQos(QosProfile profile) {
  QosSettings q = qos(profile);
  if (profile == QosProfile::kTrajectory) return q;
  if (q.durability == Durability::kTransientLocal) q.durability = Durability::kAny;
  // rviz2's goal tool and map_server keep up to 10 and 1 samples; a reader keeps at least a few, so that
  // a burst is not cut to its last sample.
  if (profile == QosProfile::kGoal) q.depth = 10;
  return q;
}

std::string_view toString(QosProfile profile) {
  switch (profile) {
    case QosProfile::kMap:
      return "map";
    case QosProfile::kTrajectory:
      return "trajectory";
    case QosProfile::kSensor:
      return "sensor";
    case QosProfile::kCommand:
      return "command";
    case QosProfile::kGoal:
      return "goal";
  }
  return "?";
}

}  // namespace dtrrt::transport
