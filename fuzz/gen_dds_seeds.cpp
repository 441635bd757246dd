// Writes the seed corpus of the DDS targets (fuzz/corpus/dds): one small, valid sample per message type, as
// the transport's Fast DDS writer serializes it, behind the byte that picks the type. Run it again after an
// IDL change: build-fuzz/bin/fuzz_dds_seeds fuzz/corpus/dds
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "dds_consumers.hpp"
#include "fastdds/convert.hpp"

namespace {

namespace m = dtrrt::msgs;  // the vendor has its own ::nav_msgs etc.
using dtrrt::fuzz::Topic;

template <class A>
void write(const std::filesystem::path& dir, const char* name, Topic topic, const A& msg) {
  using Traits = dtrrt::transport::fast::FType<A>;
  typename Traits::type sample;
  dtrrt::transport::fast::toF(msg, sample);
  typename Traits::pubsub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) {
    std::cerr << "cannot serialize " << name << "\n";
    std::exit(1);
  }
  std::ofstream out(dir / (std::string(name) + ".cdr"), std::ios::binary | std::ios::trunc);
  out.put(static_cast<char>(topic));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

m::std_msgs::Header header(const char* frame) {
  return {{1700000000, 500000000}, frame};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_dds_seeds DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);

  m::nav_msgs::OccupancyGrid map;
  map.header = header("map");
  map.info.resolution = 0.5F;
  map.info.width = 4;
  map.info.height = 3;
  map.info.origin.position = {-1.0, -1.0, 0.0};
  map.data = {0, 0, 0, 0, 0, 100, 100, 0, -1, 0, 0, 0};
  write(dir, "map", Topic::nav_msgs_OccupancyGrid, map);

  m::map_msgs::OccupancyGridUpdate update;
  update.header = header("map");
  update.x = 2;
  update.y = 1;
  update.width = 2;
  update.height = 2;
  update.data = {100, 100, 0, 0};
  write(dir, "map_update", Topic::map_msgs_OccupancyGridUpdate, update);

  m::geometry_msgs::PoseStamped goal;
  goal.header = header("map");
  goal.pose.position = {3.0, 2.0, 0.0};
  goal.pose.orientation = {0.0, 0.0, 0.3826834, 0.9238795};
  write(dir, "goal", Topic::geometry_msgs_PoseStamped, goal);

  m::nav_msgs::Odometry odom;
  odom.header = header("odom");
  odom.child_frame_id = "base_link";
  odom.pose.pose.position = {0.1, 0.05, 0.0};
  odom.twist.twist.linear.x = 0.4;
  odom.twist.twist.angular.z = 0.1;
  write(dir, "odom", Topic::nav_msgs_Odometry, odom);

  m::geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header = header("map");
  pose.pose.pose.position = {0.1, 0.0, 0.0};
  pose.pose.covariance[0] = pose.pose.covariance[7] = 0.01;
  write(dir, "pose", Topic::geometry_msgs_PoseWithCovarianceStamped, pose);

  m::sensor_msgs::LaserScan scan;
  scan.header = header("laser");
  scan.angle_min = -1.5F;
  scan.angle_max = 1.5F;
  scan.angle_increment = 0.5F;
  scan.range_min = 0.1F;
  scan.range_max = 8.0F;
  scan.ranges = {1.0F, 1.5F, 2.0F, 2.5F, 2.0F, 1.5F, 1.0F};
  write(dir, "scan", Topic::sensor_msgs_LaserScan, scan);

  m::dtrrt_msgs::Trajectory traj;
  traj.header = header("map");
  traj.id = 7;
  traj.plan_id = 1;
  for (int k = 0; k < 5; ++k) {
    const double t = 0.1 * k;
    traj.points.push_back({t, 0.5 * 0.6 * t * t, 0.0, 0.0, 0.6 * t, 0.0});
  }
  write(dir, "trajectory", Topic::dtrrt_msgs_Trajectory, traj);

  m::nav_msgs::Path path;
  path.header = header("map");
  for (int k = 0; k < 3; ++k) {
    m::geometry_msgs::PoseStamped p;
    p.header = header("map");
    p.pose.position = {0.5 * k, 0.2 * k, 0.0};
    path.poses.push_back(p);
  }
  write(dir, "plan", Topic::nav_msgs_Path, path);

  m::dtrrt_msgs::PlannerTrees trees;
  trees.header = header("map");
  trees.plan_id = 1;
  trees.workspace_nodes = {{0.0F, 0.0F, -1, m::dtrrt_msgs::WorkspaceNode::kMove},
                           {1.0F, 0.5F, 0, m::dtrrt_msgs::WorkspaceNode::kStop}};
  trees.state_nodes = {{0.0F, 0.0F, 0.0F, 0.0F, 0.0F, -1, 0, 0}, {1.0F, 0.5F, 0.4F, 0.5F, 1.2F, 0, 0, 3}};
  trees.edge_points = {{0.0F, 0.0F}, {0.5F, 0.2F}, {1.0F, 0.5F}};
  write(dir, "trees", Topic::dtrrt_msgs_PlannerTrees, trees);

  m::dtrrt_msgs::PlannerStatus status;
  status.header = header("map");
  status.plan_id = 1;
  status.status = m::dtrrt_msgs::PlannerStatus::kPathFound;
  status.reason = "path found";
  status.plan_time_s = 0.2;
  status.last_refusal = "goal_pose: goal pose holds a NaN or infinite value";
  write(dir, "planner_status", Topic::dtrrt_msgs_PlannerStatus, status);

  m::dtrrt_msgs::SimStatus sim;
  sim.header = header("map");
  sim.min_clearance = 0.4;
  sim.v = 0.5;
  write(dir, "sim_status", Topic::dtrrt_msgs_SimStatus, sim);

  m::dtrrt_msgs::ControllerStatus controller;
  controller.header = header("map");
  controller.mode = m::dtrrt_msgs::ControllerStatus::kTracking;
  controller.reason = "tracking";
  controller.cmd_v = 0.5;
  write(dir, "controller_status", Topic::dtrrt_msgs_ControllerStatus, controller);

  m::geometry_msgs::Twist twist;
  twist.linear.x = 0.5;
  twist.angular.z = 0.2;
  write(dir, "cmd_vel", Topic::geometry_msgs_Twist, twist);
  m::geometry_msgs::TwistStamped stamped;
  stamped.header = header("base_link");
  stamped.twist = twist;
  write(dir, "cmd_vel_stamped", Topic::geometry_msgs_TwistStamped, stamped);

  m::tf2_msgs::TFMessage tf;
  m::geometry_msgs::TransformStamped mount;
  mount.header = header("base_link");
  mount.child_frame_id = "laser";
  mount.transform.translation = {0.1, 0.0, 0.2};
  tf.transforms.push_back(mount);
  write(dir, "tf_static", Topic::tf2_msgs_TFMessage, tf);

  // What the fuzzers found, kept as seeds so that every pass replays it (see the tests named in each).
  // OccupancyGrid.APatchWhoseEndOverflowsIsRefused: x + width overflowed an int.
  m::map_msgs::OccupancyGridUpdate farUpdate = update;
  farUpdate.x = 1828716544;
  farUpdate.width = 1526726656;
  farUpdate.height = 0;
  farUpdate.data.clear();
  write(dir, "regression_update_overflow", Topic::map_msgs_OccupancyGridUpdate, farUpdate);
  // ObstacleLayer.HugeRangesAreCutAtTheMapsEdge: cells past INT_MAX.
  m::sensor_msgs::LaserScan farScan = scan;
  farScan.range_max = 1e20F;
  farScan.angle_max = farScan.angle_min + farScan.angle_increment;
  farScan.ranges = {1e19F, std::numeric_limits<float>::infinity()};
  write(dir, "regression_scan_huge_range", Topic::sensor_msgs_LaserScan, farScan);
  return 0;
}
