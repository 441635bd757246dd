#pragma once
// The planner process: DT-RRT's Algorithm II at a control-cycle cadence over DDS. Callbacks only store what
// arrived; the cycle thread owns the planner.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/core/expected.hpp"
#include "dtrrt/services/throttled_log.hpp"
#include "dtrrt/transport/transport.hpp"
#include "executive.hpp"
#include "planner_params.hpp"

namespace dtrrt::planner {

class PlannerNode {
 public:
  static core::Expected<std::unique_ptr<PlannerNode>> create(const PlannerNodeParams& params,
                                                             const transport::TransportOptions& transport);
  int run();

 private:
  struct Inbox {
    std::optional<msgs::nav_msgs::OccupancyGrid> map;
    std::vector<msgs::map_msgs::OccupancyGridUpdate> updates;
    std::optional<msgs::geometry_msgs::PoseStamped> goal;
    std::optional<RobotFeedback> feedback;
    std::optional<PoseEstimate> pose;
    double firstPoseArrival = -1.0;  // steady seconds of the first pose since the last drain
  };

  PlannerNode(PlannerNodeParams params, core::RobotLimits limits, core::PlannerParams plannerParams);
  std::string connect(const transport::TransportOptions& transport);
  void drainInbox(double now);
  void publish(double now, const std::optional<core::Trajectory>& traj);

  PlannerNodeParams params_;
  Executive exec_;
  std::mutex inboxMutex_;
  Inbox inbox_;
  std::optional<RobotFeedback> feedback_;
  std::optional<PoseEstimate> pose_;
  std::uint64_t planId_ = 0;
  msgs::builtin_interfaces::Time goalStamp_;
  std::uint64_t trajectoryId_ = 0;
  double pendingPoseArrival_ = -1.0;
  std::vector<double> poseToTrajectoryMs_;  // latency from a pose's arrival to the next trajectory sent
  services::ThrottledLog badInput_;

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::Trajectory>> trajPub_;
  std::unique_ptr<transport::Publisher<msgs::nav_msgs::Path>> pathPub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::PlannerTrees>> treesPub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::PlannerStatus>> statusPub_;
  std::unique_ptr<transport::Subscriber<msgs::nav_msgs::OccupancyGrid>> mapSub_;
  std::unique_ptr<transport::Subscriber<msgs::map_msgs::OccupancyGridUpdate>> updateSub_;
  std::unique_ptr<transport::Subscriber<msgs::geometry_msgs::PoseStamped>> goalSub_;
  std::unique_ptr<transport::Subscriber<msgs::nav_msgs::Odometry>> odomSub_;
  std::unique_ptr<transport::Subscriber<msgs::geometry_msgs::PoseWithCovarianceStamped>> poseSub_;
};

}  // namespace dtrrt::planner
