// Every node's handling of one received sample, as in its subscriber callback and the loop that drains it,
// without DDS: the planner's, simulator's, mapping's, localization's, mission's and bridge's conversions and
// checks. A refusal is the expected outcome for most inputs; only a crash, a sanitizer report or an
// exception (the nodes never expect one here) is a finding.
#include "dds_consumers.hpp"

#include <cmath>

#include "base_model.hpp"
#include "controller.hpp"
#include "controller_adapter.hpp"
#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/localization/pose_estimator.hpp"
#include "dtrrt/mapping/obstacle_layer.hpp"
#include "dtrrt/runtime/grid_msgs.hpp"
#include "dtrrt/runtime/motion_gate.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "executive.hpp"
#include "foxglove_adapter.hpp"
#include "localization_adapter.hpp"
#include "mapping_adapter.hpp"
#include "mission_adapter.hpp"
#include "planner_adapter.hpp"
#include "sim_adapter.hpp"

namespace dtrrt::fuzz {
namespace {

// A small map with a wall, standing for the map a node already holds when a patch or a scan arrives.
const core::OccupancyGrid& heldGrid() {
  static const core::OccupancyGrid grid =
      core::gridFromAscii({"........", "...##...", "...##...", "........", "........", "........"}, 0.5, {});
  return grid;
}

msgs::nav_msgs::OccupancyGrid heldMapMsg() {
  const auto& g = heldGrid();
  msgs::nav_msgs::OccupancyGrid m;
  m.header.frame_id = "map";
  m.info.resolution = static_cast<float>(g.resolution);
  m.info.width = static_cast<std::uint32_t>(g.width);
  m.info.height = static_cast<std::uint32_t>(g.height);
  m.data = g.cells;
  return m;
}

// The motion gates of the planner and the mission, fresh for each input with one sample already taken, so
// that the jump check runs.
runtime::MotionGate gateAfterOrigin(double stamp) {
  runtime::MotionGate gate;
  (void)gate.check(0.0, 0.0, 0.0, stamp - 0.1);
  return gate;
}

planner::Executive makeExecutive() {
  planner::Executive exec(core::RobotLimits{}, core::PlannerParams{}, planner::ExecutiveParams{}, 1);
  (void)exec.setMap(heldGrid());
  return exec;
}

}  // namespace

void consume(const msgs::nav_msgs::OccupancyGrid& msg) {
  auto grid = runtime::gridFromMsg(msg);  // planner, mission, bridge
  if (!grid) return;
  planner::Executive exec(core::RobotLimits{}, core::PlannerParams{}, planner::ExecutiveParams{}, 1);
  (void)exec.setMap(*grid);
  (void)bridge::extentOf(msg);
  (void)bridge::gridMessage(msg);
}

void consume(const msgs::map_msgs::OccupancyGridUpdate& msg) {
  if (runtime::checkUpdate(msg)) {  // planner: checkUpdate, then the executive's patch
    planner::Executive exec = makeExecutive();
    (void)exec.applyPatch(msg.x, msg.y, static_cast<int>(msg.width), static_cast<int>(msg.height), msg.data);
  }
  core::OccupancyGrid grid = heldGrid();  // mission
  (void)runtime::applyUpdate(grid, msg);
  msgs::nav_msgs::OccupancyGrid map = heldMapMsg();  // bridge
  (void)bridge::patchMap(map, msg);
}

void consume(const msgs::geometry_msgs::PoseStamped& msg) {
  (void)planner::goalFromMsg(msg, 0.5, "map");
}

void consume(const msgs::nav_msgs::Odometry& msg) {
  if (auto f = planner::feedbackFromMsg(msg)) {  // planner
    (void)gateAfterOrigin(f->stamp).check(f->state.x, f->state.y, f->state.theta, f->stamp);
  }
  const auto& pose = msg.pose.pose;  // mission
  if (auto yaw = runtime::unitYaw(pose.orientation)) {
    const double stamp = runtime::toSeconds(msg.header.stamp);
    (void)gateAfterOrigin(stamp).check(pose.position.x, pose.position.y, *yaw, stamp);
  }
  (void)mapping::poseOf(pose);  // mapping, with odom as its pose source
  localization::PoseEstimator estimator(localization::NoiseParams{});  // localization, live
  const localization::TruthSample truth = localization::toTruth(msg);
  (void)estimator.addTruth(truth, truth.stamp_ns);
  (void)estimator.popDue(truth.stamp_ns);
}

void consume(const msgs::geometry_msgs::PoseWithCovarianceStamped& msg) {
  if (auto e = planner::poseFromMsg(msg)) {  // planner (pose or amcl_pose)
    (void)gateAfterOrigin(e->stamp).check(e->pose.x, e->pose.y, e->pose.theta, e->stamp);
  }
  (void)mapping::poseOf(msg.pose.pose);    // mapping, with pose as its pose source
  if (runtime::isFinite(msg.pose.pose)) {  // bridge
    (void)bridge::frameTransformMessage(msg, "base_link");
    (void)bridge::poseInFrameMessage(msg);
  }
}

void consume(const msgs::sensor_msgs::LaserScan& msg) {
  mapping::ObstacleLayer layer(heldGrid());  // mapping, the robot in the free middle of the map
  (void)layer.addScan(mapping::toScan(msg), mapping::sensorPose({1.0, 1.0, 0.3}, {0.1, 0.0, 0.0}));
  msgs::geometry_msgs::Transform mount;  // bridge
  mount.translation.x = 0.1;
  (void)bridge::laserScanMessage(msg, "base_link", mount);
}

void consume(const msgs::dtrrt_msgs::Trajectory& msg) {
  // Onboard controller: received now, on its own clock, by a robot at rest at the origin; then a few control
  // cycles.
  controller::TimedTrajectory traj = controller::fromMsg(msg);
  const double now = std::isfinite(traj.start) ? traj.start : 0.0;
  controller::ControllerParams params;
  params.collisionMonitor = false;
  controller::Controller c{params};
  c.onOdometry({now, core::State{}});
  c.onMapToOdom({}, now);
  (void)c.step(now, 0.02);
  if (c.onTrajectory(std::move(traj), msg.header.frame_id, now)) {
    for (int k = 1; k <= 3; ++k) (void)c.step(now + 0.02 * k, 0.02);
  }
  (void)mission::trajectoryFromMsg(msg);        // mission
  (void)bridge::trajectoryMessage(msg, "map");  // bridge
}

void consume(const msgs::nav_msgs::Path& msg) {
  (void)bridge::pathMessage(msg);
}

void consume(const msgs::dtrrt_msgs::PlannerTrees& msg) {
  (void)mission::treesFromMsg(msg);
  (void)bridge::treesMessage(msg, "map", 4096);
}

void consume(const msgs::dtrrt_msgs::PlannerStatus& msg) {
  (void)mission::statusName(msg.status);
  (void)bridge::plannerStatusJson(msg);
}

void consume(const msgs::dtrrt_msgs::SimStatus& msg) {
  (void)bridge::simStatusJson(msg);
}

void consume(const msgs::dtrrt_msgs::ControllerStatus& msg) {
  (void)bridge::controllerStatusJson(msg);
}

// The simulated base: a command, then a few steps of its dynamics and odometry.
void baseTakes(const msgs::geometry_msgs::Twist& t, double stamp) {
  sim::BaseModel base(sim::BaseParams{}, {});
  (void)base.command({t.linear.x, t.angular.z}, 10.0, stamp);
  for (int k = 0; k < 5; ++k) base.step(10.0 + 0.01 * k, 0.01);
}

void consume(const msgs::geometry_msgs::Twist& msg) {
  baseTakes(msg, -1.0);
}

void consume(const msgs::geometry_msgs::TwistStamped& msg) {
  baseTakes(msg.twist, runtime::toSeconds(msg.header.stamp));
}

void consume(const msgs::tf2_msgs::TFMessage& msg) {
  // The bridge keeps the laser's mount from tf_static and places scans with it.
  for (const auto& t : msg.transforms) {
    if (t.header.frame_id != "base_link") continue;
    msgs::sensor_msgs::LaserScan scan;
    scan.ranges = {1.0F, 2.0F};
    (void)bridge::laserScanMessage(scan, "base_link", t.transform);
  }
}

}  // namespace dtrrt::fuzz
