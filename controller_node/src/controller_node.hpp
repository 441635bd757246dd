#pragma once
// The robot's own process, the one that stays onboard: it follows the planner's trajectory on the base's
// odometry, placed in the map by the localization's map -> odom, and sends cmd_vel to the base every control
// cycle. It runs unchanged on a real robot and on the simulator.
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "controller.hpp"
#include "controller_params.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/motion_gate.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/runtime/refusal_counter.hpp"
#include "dtrrt/runtime/throttled_log.hpp"
#include "dtrrt/transport/transport.hpp"
#include "writer_binding.hpp"

namespace dtrrt::controller {

class ControllerNode {
 public:
  static Expected<std::unique_ptr<ControllerNode>> create(const ControllerNodeParams& params,
                                                          const transport::TransportOptions& transport);
  int run();

 private:
  ControllerNode(ControllerNodeParams params, core::RobotLimits limits);
  Expected<void> connect(const transport::TransportOptions& transport);
  Expected<void> connectInputs();
  Expected<void> connectFleet();
  void drainInbox(double now);
  void sendCommand(const core::Velocity& cmd, double now);
  void publishStatus(double now);
  void logNotices();
  std::string summaryJson() const;
  /// This robot's clock: the wall clock, offset by clock_offset_s (a robot whose clock is not synchronised).
  double clock() const { return runtime::wallSeconds() + params_.clock_offset_s; }

  ControllerNodeParams params_;
  core::RobotLimits limits_;
  Controller controller_;
  ControlMode lastMode_ = ControlMode::Idle;
  std::string lastReason_;

  // Filled by DDS callbacks, drained by the loop.
  mutable std::mutex inboxMutex_;
  struct Inbox {
    std::vector<std::pair<TimedTrajectory, std::string>> trajectories;  // with their frames
    std::string plannerLost;
    std::optional<OdomSample> odom;
    double odomArrival = -1.0;  // steady s of the first odometry since the last drain
    std::optional<core::Pose2> mapToOdom;
    double mapToOdomStamp = 0.0;
    std::optional<ScanSample> scan;
    std::vector<std::string> refusals;  // "input: reason"
    std::vector<std::string> ignored;   // trajectories of another planner
  } inbox_;
  WriterBinding<transport::WriterId> binding_;
  runtime::MotionGate odomGate_;  // odometry steps the robot cannot have made are refused
  // tf_static as heard: each child frame's parent and pose in it. The laser's mounting on the base is the
  // chain from the base frame to the scan's frame (TurtleBot 3: base_footprint -> base_link -> base_scan).
  std::map<std::string, std::pair<std::string, core::Pose2>> staticFrames_;
  std::optional<core::Pose2> mountOf(const std::string& frame) const;
  struct HeardBody {
    msgs::dtrrt_msgs::FleetBody body;
    double arrival = 0.0;
  };
  std::map<std::string, HeardBody> otherBodies_;
  std::string robotId_;

  runtime::RefusalCounter refusals_;
  std::uint64_t refusedTrajectories_ = 0;
  runtime::ThrottledLog badInput_;

  // Figures for the summary.
  std::vector<double> crossTrack_, alongTrack_;  // |m| while tracking
  std::vector<double> periodMs_;                 // between cmd_vel sends
  std::vector<double> odomToCmdMs_;              // odometry arrival to the next cmd_vel sent
  double pendingOdomArrival_ = -1.0;
  double lastSend_ = -1.0;
  std::uint64_t commandsSent_ = 0;

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Publisher<msgs::geometry_msgs::Twist>> twistPub_;
  std::unique_ptr<transport::Publisher<msgs::geometry_msgs::TwistStamped>> twistStampedPub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::ControllerStatus>> statusPub_;
  std::unique_ptr<transport::Subscriber<msgs::dtrrt_msgs::Trajectory>> trajSub_;
  std::unique_ptr<transport::Subscriber<msgs::nav_msgs::Odometry>> odomSub_;
  std::unique_ptr<transport::Subscriber<msgs::tf2_msgs::TFMessage>> tfSub_;
  std::unique_ptr<transport::Subscriber<msgs::tf2_msgs::TFMessage>> tfStaticSub_;
  std::unique_ptr<transport::Subscriber<msgs::sensor_msgs::LaserScan>> scanSub_;
  std::unique_ptr<transport::Subscriber<msgs::dtrrt_msgs::FleetBody>> bodySub_;
};

}  // namespace dtrrt::controller
