#pragma once
// The mission client: sends a goal, follows the robot to it, prints progress, and ends with a summary and a
// picture of the executed path over the planner's final trees. The demo and the integration tests end with
// it.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/types.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/motion_gate.hpp"
#include "dtrrt/runtime/throttled_log.hpp"
#include "dtrrt/transport/transport.hpp"
#include "mission_params.hpp"

namespace dtrrt::mission {

/// Exit codes: the goal was reached without a collision; it was not (timeout or collision); the planner
/// refused the goal.
enum ExitCode { kReached = 0, kFailed = 1, kRejected = 3 };

class MissionNode {
 public:
  static Expected<std::unique_ptr<MissionNode>> create(const MissionParams& params,
                                                       const transport::TransportOptions& transport);
  int run();

 private:
  struct Latest {
    std::optional<msgs::nav_msgs::Odometry> odom;
    std::optional<msgs::dtrrt_msgs::SimStatus> sim;
    std::optional<msgs::dtrrt_msgs::ControllerStatus> controller;
    std::optional<msgs::dtrrt_msgs::PlannerStatus> planner;
    std::optional<msgs::dtrrt_msgs::PlannerTrees> trees;
    std::optional<msgs::dtrrt_msgs::Trajectory> trajectory;
    std::optional<msgs::nav_msgs::OccupancyGrid> map;
    std::vector<msgs::map_msgs::OccupancyGridUpdate> updates;
  };

  explicit MissionNode(MissionParams params, core::RobotLimits limits);
  Expected<void> connect(const transport::TransportOptions& transport);
  void absorb(double now);
  void printProgress(double now) const;
  int finish(double now, const std::string& outcome, int code);
  void writePicture() const;

  MissionParams params_;
  core::RobotLimits limits_;
  core::Goal goal_;
  std::mutex mutex_;
  Latest inbox_;
  runtime::MotionGate odomGate_;  // guarded by mutex_
  runtime::ThrottledLog refusals_;
  Latest latest_;
  double plannerCpuMax_ = 0.0;  // highest planner CPU share its status reported (%)
  std::optional<core::OccupancyGrid> grid_;
  std::optional<core::OccupancyGrid> staticGrid_;
  std::vector<core::Point2> executed_;
  std::optional<core::Pose2> start_;
  double startTime_ = 0.0;
  double motionTime_ = -1.0;
  double reachTime_ = -1.0;
  double lowerBound_ = -1.0;
  std::vector<core::Point2> lowerBoundPath_;
  std::uint64_t trajectories_ = 0;
  std::string lastPlannerStatus_;

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Publisher<msgs::geometry_msgs::PoseStamped>> goalPub_;
  std::vector<std::shared_ptr<void>> subscriptions_;
};

}  // namespace dtrrt::mission
