#pragma once
// The planner process: DT-RRT's Algorithm II at a control-cycle cadence over DDS. Callbacks only store what
// arrived; the cycle thread owns the planner.
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/core/frames.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/frame_msgs.hpp"
#include "dtrrt/runtime/motion_gate.hpp"
#include "dtrrt/runtime/refusal_counter.hpp"
#include "dtrrt/runtime/throttled_log.hpp"
#include "dtrrt/transport/transport.hpp"
#include "executive.hpp"
#include "planner_params.hpp"

namespace dtrrt::planner {

class PlannerNode {
 public:
  static Expected<std::unique_ptr<PlannerNode>> create(const PlannerNodeParams& params,
                                                       const transport::TransportOptions& transport);
  int run();

 private:
  struct Inbox {
    std::optional<msgs::nav_msgs::OccupancyGrid> map;
    std::vector<msgs::map_msgs::OccupancyGridUpdate> updates;
    std::vector<msgs::geometry_msgs::PoseStamped> goals;
    std::optional<runtime::OdometryReading> odom;
    std::optional<runtime::StampedPose> mapToOdom;
    std::optional<runtime::StampedPose> pose;
    double firstPoseArrival = -1.0;     // steady seconds of the first pose since the last drain
    double firstUpdateArrival = -1.0;   // steady seconds of the first map update since the last drain
    std::vector<std::string> refusals;  // "input: reason" of every sample refused since the last drain
  };

  PlannerNode(PlannerNodeParams params, core::RobotLimits limits, core::PlannerParams plannerParams);
  Expected<void> connect(const transport::TransportOptions& transport);
  void drainInbox(double now);
  void publish(double now, const std::optional<core::Trajectory>& traj);
  void planCycle(std::chrono::steady_clock::time_point stopAt, bool improve);
  double cpuPercent();
  void takeGoal(const msgs::geometry_msgs::PoseStamped& msg, double now);
  void noteRefusal(const std::string& input, const std::string& reason);
  void onPose(const msgs::geometry_msgs::PoseWithCovarianceStamped& msg, bool alias);
  void logTrouble();
  /// The robot in frame_id now, or why it cannot be placed.
  Expected<RobotFeedback> robotNow(double now) const;

  PlannerNodeParams params_;
  Executive exec_;
  mutable std::mutex inboxMutex_;
  Inbox inbox_;
  core::FrameChain frames_;        // odometry and map -> odom: the robot in frame_id
  std::string odomFrameHeard_;     // the frame of the last odometry refused for it (for the status)
  double lastTfMapToOdom_ = -1e9;  // steady s of the last map -> odom heard on tf
  std::optional<core::Pose2>
      appliedMapToOdom_;        // map -> odom as of the last cycle: the next correction's origin
  std::uint64_t requests_ = 0;  // goal messages received
  std::map<std::uint64_t, msgs::builtin_interfaces::Time> requestStamps_;
  std::uint64_t loggedRefusal_ = 0;
  std::string loggedTrouble_;
  std::uint64_t mapUpdates_ = 0;  // applied (info: the planner summary; each one is logged at debug level) //
                                  // goal and cause of the last "why it does not plan" log line
  runtime::RefusalCounter refusals_;  // every input refused, per input and reason, for the status
  // Guarded by inboxMutex_: the DDS callbacks check every odometry and pose step against the robot's limits.
  runtime::MotionGate odomGate_;
  runtime::MotionGate poseGate_;
  double lastPrimaryPose_ = -1e9;  // steady seconds of the last sample on pose_topic (it wins over the alias)
  std::uint64_t trajectoryId_ = 0;
  double pendingPoseArrival_ = -1.0;
  std::vector<double> poseToTrajectoryMs_;  // latency from a pose's arrival to the next trajectory sent
  double pendingUpdateArrival_ = -1.0;
  std::atomic<bool> updatePending_{false};    // a map or map update is in the inbox (set under inboxMutex_)
  std::vector<double> updateToTrajectoryMs_;  // from a map update's arrival to the repaired trajectory sent
  std::vector<std::pair<double, double>> cpuWindow_;  // (steady s, thread CPU s) at the last cycles' starts
  double cpuSum_ = 0.0, cpuWall_ = 0.0;               // for the mean in the summary
  runtime::ThrottledLog badInput_;

  std::unique_ptr<transport::Subscriber<msgs::tf2_msgs::TFMessage>> tfSub_;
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
  std::unique_ptr<transport::Subscriber<msgs::geometry_msgs::PoseWithCovarianceStamped>> poseAliasSub_;
};

}  // namespace dtrrt::planner
