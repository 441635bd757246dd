// Application message types: one plain C++ struct per IDL type, whatever the DDS vendor.
// Names mirror ROS 2 (`nav_msgs/msg/OccupancyGrid` is `dtrrt::msgs::nav_msgs::OccupancyGrid`); the wire type
// is `nav_msgs::msg::dds_::OccupancyGrid_` from idl/. Field lists and bounds are in message_fields.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dtrrt::msgs {

namespace builtin_interfaces {
struct Time {
  int32_t sec = 0;
  uint32_t nanosec = 0;
  bool operator==(const Time&) const = default;
};
}  // namespace builtin_interfaces

namespace std_msgs {
struct Header {
  builtin_interfaces::Time stamp;
  std::string frame_id;  // at most 255 characters
  bool operator==(const Header&) const = default;
};
}  // namespace std_msgs

namespace geometry_msgs {
struct Point {
  double x = 0, y = 0, z = 0;
  bool operator==(const Point&) const = default;
};
struct Vector3 {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vector3&) const = default;
};
struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
  bool operator==(const Quaternion&) const = default;
};
struct Pose {
  Point position;
  Quaternion orientation;
  bool operator==(const Pose&) const = default;
};
struct PoseStamped {
  std_msgs::Header header;
  Pose pose;
  bool operator==(const PoseStamped&) const = default;
};
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};  // row-major 6x6 over (x, y, z, rot x, rot y, rot z)
  bool operator==(const PoseWithCovariance&) const = default;
};
struct PoseWithCovarianceStamped {
  std_msgs::Header header;
  PoseWithCovariance pose;
  bool operator==(const PoseWithCovarianceStamped&) const = default;
};
struct Twist {
  Vector3 linear;
  Vector3 angular;
  bool operator==(const Twist&) const = default;
};
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
  bool operator==(const TwistWithCovariance&) const = default;
};
}  // namespace geometry_msgs

namespace nav_msgs {
struct MapMetaData {
  builtin_interfaces::Time map_load_time;
  float resolution = 0;  // m/cell
  uint32_t width = 0;
  uint32_t height = 0;
  geometry_msgs::Pose origin;  // pose of cell (0, 0)
  bool operator==(const MapMetaData&) const = default;
};
struct OccupancyGrid {
  std_msgs::Header header;
  MapMetaData info;
  std::vector<int8_t> data;  // row-major, -1 unknown, 0..100 occupancy; at most 16777216 cells
  bool operator==(const OccupancyGrid&) const = default;
};
struct Odometry {
  std_msgs::Header header;
  std::string child_frame_id;  // at most 255 characters
  geometry_msgs::PoseWithCovariance pose;
  geometry_msgs::TwistWithCovariance twist;
  bool operator==(const Odometry&) const = default;
};
struct Path {
  std_msgs::Header header;
  std::vector<geometry_msgs::PoseStamped> poses;  // at most 65536
  bool operator==(const Path&) const = default;
};
}  // namespace nav_msgs

namespace map_msgs {
struct OccupancyGridUpdate {
  std_msgs::Header header;
  int32_t x = 0;
  int32_t y = 0;
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<int8_t> data;  // width * height cells, row-major; at most 16777216
  bool operator==(const OccupancyGridUpdate&) const = default;
};
}  // namespace map_msgs

namespace sensor_msgs {
struct LaserScan {
  std_msgs::Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0;
  float time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges;       // at most 16384
  std::vector<float> intensities;  // at most 16384
  bool operator==(const LaserScan&) const = default;
};
}  // namespace sensor_msgs

namespace dtrrt_msgs {
struct TrajectoryPoint {
  double t = 0;  // s after Trajectory::header.stamp
  double x = 0, y = 0, theta = 0, v = 0, omega = 0;
  bool operator==(const TrajectoryPoint&) const = default;
};
struct Trajectory {
  std_msgs::Header header;
  uint64_t id = 0;                      // unique per published trajectory
  uint64_t plan_id = 0;                 // the goal request it belongs to
  std::vector<TrajectoryPoint> points;  // at most 65536
  bool operator==(const Trajectory&) const = default;
};

struct TreePoint {
  float x = 0, y = 0;
  bool operator==(const TreePoint&) const = default;
};
struct WorkspaceNode {
  static constexpr uint8_t kStop = 0;
  static constexpr uint8_t kMove = 1;
  float x = 0, y = 0;
  int32_t parent = -1;  // index into PlannerTrees::workspace_nodes, -1 for the root
  uint8_t type = kStop;
  bool operator==(const WorkspaceNode&) const = default;
};
struct StateNode {
  float x = 0, y = 0, theta = 0, v = 0;
  float cost = 0;           // time to reach, s
  int32_t parent = -1;      // index into PlannerTrees::state_nodes, -1 for the root
  uint32_t edge_begin = 0;  // edge from the parent: edge_points[edge_begin, edge_begin + edge_count)
  uint32_t edge_count = 0;
  bool operator==(const StateNode&) const = default;
};
struct PlannerTrees {
  std_msgs::Header header;
  uint64_t plan_id = 0;
  std::vector<WorkspaceNode> workspace_nodes;  // at most 262144
  std::vector<StateNode> state_nodes;          // at most 262144
  std::vector<TreePoint> edge_points;          // at most 4194304
  bool operator==(const PlannerTrees&) const = default;
};

enum class PlannerStatusCode : uint8_t {
  kIdle = 0,
  kPlanning = 1,
  kPathFound = 2,    // a trajectory reaches the goal region
  kPartial = 3,      // best effort toward the goal, not there yet
  kGoalReached = 4,  // the robot is in the goal region
  kNoPath = 5,
  kInvalidGoal = 6,
  kInvalidStart = 7,
  kNoMap = 8,
  kError = 9,
};
struct PlannerStatus {
  std_msgs::Header header;
  uint64_t plan_id = 0;
  PlannerStatusCode status = PlannerStatusCode::kIdle;
  std::string reason;         // at most 1023 characters
  bool goal_reached = false;  // the best trajectory ends inside the goal region
  double plan_time_s = -1;    // request to first trajectory reaching the goal region; -1 until then
  double elapsed_s = 0;       // planning time spent on this plan so far
  uint64_t iterations = 0;
  uint32_t workspace_nodes = 0;
  uint32_t state_nodes = 0;
  double best_cost_s = -1;  // travel time of the best trajectory; -1 if none
  uint64_t replans = 0;     // UpdateTargetTrajectory calls on this plan
  builtin_interfaces::Time goal_stamp;  // header stamp of the goal this status is about
  uint64_t refused_inputs = 0;           // samples refused since the start
  std::string last_refusal;              // at most 255 characters: which input and why
  builtin_interfaces::Time refused_goal_stamp;  // header stamp of the last goal refused
  std::string refused_goal_reason;              // at most 255 characters
  bool operator==(const PlannerStatus&) const = default;
};

// The simulator's view of the robot. mode: 0 idle, 1 tracking, 2 braking, 3 stopped.
struct SimStatus {
  std_msgs::Header header;
  uint8_t mode = 0;
  std::string reason;  // at most 255 characters
  uint64_t trajectory_id = 0;
  uint32_t collisions = 0;
  bool in_collision = false;
  double min_clearance = 0;
  double distance_travelled = 0;
  double x = 0, y = 0, theta = 0, v = 0, omega = 0;
  uint32_t trajectory_writers = 0;    // writers of the trajectory topic heard in the last few seconds
  uint64_t ignored_trajectories = 0;  // samples from writers other than the one the robot follows
  uint64_t refused_trajectories = 0;  // samples the onboard controller refused
  std::string last_refusal;           // at most 255 characters
  bool operator==(const SimStatus&) const = default;
};
}  // namespace dtrrt_msgs

}  // namespace dtrrt::msgs
