// One field list per message type. Converters to each vendor's generated type, bound checks and test
// helpers are all written once over these lists, so adding a field means editing messages.hpp, this file and
// the IDL, nothing else. F(field, bound): bound is the IDL bound of a string or sequence, 0 when none.
#pragma once

#include <cstddef>
#include <string_view>
#include <type_traits>

#include "dtrrt/transport/messages.hpp"

// X(package, Type) for every message type, nested types before the types that hold them.
#define DTRRT_MESSAGE_TYPES(X)                \
  X(builtin_interfaces, Time)                 \
  X(std_msgs, Header)                         \
  X(geometry_msgs, Point)                     \
  X(geometry_msgs, Vector3)                   \
  X(geometry_msgs, Quaternion)                \
  X(geometry_msgs, Pose)                      \
  X(geometry_msgs, PoseStamped)               \
  X(geometry_msgs, PoseWithCovariance)        \
  X(geometry_msgs, PoseWithCovarianceStamped) \
  X(geometry_msgs, Twist)                     \
  X(geometry_msgs, TwistWithCovariance)       \
  X(nav_msgs, MapMetaData)                    \
  X(nav_msgs, OccupancyGrid)                  \
  X(nav_msgs, Odometry)                       \
  X(nav_msgs, Path)                           \
  X(map_msgs, OccupancyGridUpdate)            \
  X(sensor_msgs, LaserScan)                   \
  X(dtrrt_msgs, TrajectoryPoint)              \
  X(dtrrt_msgs, Trajectory)                   \
  X(dtrrt_msgs, TreePoint)                    \
  X(dtrrt_msgs, WorkspaceNode)                \
  X(dtrrt_msgs, StateNode)                    \
  X(dtrrt_msgs, PlannerTrees)                 \
  X(dtrrt_msgs, PlannerStatus)                                                                              \
  X(dtrrt_msgs, SimStatus)

#define DTRRT_FIELDS_builtin_interfaces_Time(F) F(sec, 0) F(nanosec, 0)
#define DTRRT_FIELDS_std_msgs_Header(F) F(stamp, 0) F(frame_id, 255)
#define DTRRT_FIELDS_geometry_msgs_Point(F) F(x, 0) F(y, 0) F(z, 0)
#define DTRRT_FIELDS_geometry_msgs_Vector3(F) F(x, 0) F(y, 0) F(z, 0)
#define DTRRT_FIELDS_geometry_msgs_Quaternion(F) F(x, 0) F(y, 0) F(z, 0) F(w, 0)
#define DTRRT_FIELDS_geometry_msgs_Pose(F) F(position, 0) F(orientation, 0)
#define DTRRT_FIELDS_geometry_msgs_PoseStamped(F) F(header, 0) F(pose, 0)
#define DTRRT_FIELDS_geometry_msgs_PoseWithCovariance(F) F(pose, 0) F(covariance, 0)
#define DTRRT_FIELDS_geometry_msgs_PoseWithCovarianceStamped(F) F(header, 0) F(pose, 0)
#define DTRRT_FIELDS_geometry_msgs_Twist(F) F(linear, 0) F(angular, 0)
#define DTRRT_FIELDS_geometry_msgs_TwistWithCovariance(F) F(twist, 0) F(covariance, 0)
#define DTRRT_FIELDS_nav_msgs_MapMetaData(F) \
  F(map_load_time, 0) F(resolution, 0) F(width, 0) F(height, 0) F(origin, 0)
#define DTRRT_FIELDS_nav_msgs_OccupancyGrid(F) F(header, 0) F(info, 0) F(data, 16777216)
#define DTRRT_FIELDS_nav_msgs_Odometry(F) F(header, 0) F(child_frame_id, 255) F(pose, 0) F(twist, 0)
#define DTRRT_FIELDS_nav_msgs_Path(F) F(header, 0) F(poses, 65536)
#define DTRRT_FIELDS_map_msgs_OccupancyGridUpdate(F) \
  F(header, 0) F(x, 0) F(y, 0) F(width, 0) F(height, 0) F(data, 16777216)
#define DTRRT_FIELDS_sensor_msgs_LaserScan(F)                                                                \
  F(header, 0)                                                                                               \
  F(angle_min, 0) F(angle_max, 0) F(angle_increment, 0) F(time_increment, 0) F(scan_time, 0) F(range_min, 0) \
      F(range_max, 0) F(ranges, 16384) F(intensities, 16384)
#define DTRRT_FIELDS_dtrrt_msgs_TrajectoryPoint(F) F(t, 0) F(x, 0) F(y, 0) F(theta, 0) F(v, 0) F(omega, 0)
#define DTRRT_FIELDS_dtrrt_msgs_Trajectory(F) F(header, 0) F(id, 0) F(plan_id, 0) F(points, 65536)
#define DTRRT_FIELDS_dtrrt_msgs_TreePoint(F) F(x, 0) F(y, 0)
#define DTRRT_FIELDS_dtrrt_msgs_WorkspaceNode(F) F(x, 0) F(y, 0) F(parent, 0) F(type, 0)
#define DTRRT_FIELDS_dtrrt_msgs_StateNode(F) \
  F(x, 0) F(y, 0) F(theta, 0) F(v, 0) F(cost, 0) F(parent, 0) F(edge_begin, 0) F(edge_count, 0)
#define DTRRT_FIELDS_dtrrt_msgs_PlannerTrees(F) \
  F(header, 0) F(plan_id, 0) F(workspace_nodes, 262144) F(state_nodes, 262144) F(edge_points, 4194304)
#define DTRRT_FIELDS_dtrrt_msgs_PlannerStatus(F)                                                  \
  F(header, 0)                                                                                    \
  F(plan_id, 0) F(status, 0) F(reason, 1023) F(goal_reached, 0) F(plan_time_s, 0) F(elapsed_s, 0) \
      F(iterations, 0) F(workspace_nodes, 0) F(state_nodes, 0) F(best_cost_s, 0) F(replans, 0) F(goal_stamp, 0) \
          F(refused_inputs, 0) F(last_refusal, 255) F(refused_goal_stamp, 0) F(refused_goal_reason, 255)
#define DTRRT_FIELDS_dtrrt_msgs_SimStatus(F)                                                                   \
  F(header, 0) F(mode, 0) F(reason, 255) F(trajectory_id, 0) F(collisions, 0) F(in_collision, 0)              \
      F(min_clearance, 0) F(distance_travelled, 0) F(x, 0) F(y, 0) F(theta, 0) F(v, 0) F(omega, 0) \
          F(trajectory_writers, 0) F(ignored_trajectories, 0) F(refused_trajectories, 0) F(last_refusal, 255)

namespace dtrrt::msgs {

enum class MessageType {
#define DTRRT_ENUM_(pkg, T) pkg##_##T,
  DTRRT_MESSAGE_TYPES(DTRRT_ENUM_)
#undef DTRRT_ENUM_
};

// Defined for message types only.
template <class T>
struct MessageTraits;

#define DTRRT_TRAITS_(pkg, T)                                                     \
  template <>                                                                     \
  struct MessageTraits<pkg::T> {                                                  \
    static constexpr MessageType kType = MessageType::pkg##_##T;                  \
    static constexpr std::string_view kDdsTypeName = #pkg "::msg::dds_::" #T "_"; \
    static constexpr std::string_view kRosName = #pkg "/msg/" #T;                 \
  };
DTRRT_MESSAGE_TYPES(DTRRT_TRAITS_)
#undef DTRRT_TRAITS_

template <class T>
concept Message = requires {
  MessageTraits<std::remove_cvref_t<T>>::kType;
};

// visitFields(msg, v) calls v(name, field, bound) for every field, in IDL order.
#define DTRRT_VISIT_FIELD_(name, bound) v(#name, m.name, std::size_t{bound});
#define DTRRT_VISIT_(pkg, T)                     \
  template <class V>                             \
  void visitFields(const pkg::T& m, V&& v) {     \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_VISIT_FIELD_) \
  }                                              \
  template <class V>                             \
  void visitFields(pkg::T& m, V&& v) {           \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_VISIT_FIELD_) \
  }
DTRRT_MESSAGE_TYPES(DTRRT_VISIT_)
#undef DTRRT_VISIT_
#undef DTRRT_VISIT_FIELD_

}  // namespace dtrrt::msgs
