#pragma once
// The robot simulator process: integrates the dynamics at a fixed rate in the world, runs the onboard
// controller on the received trajectory, and publishes odometry, ground truth, a laser scan and its status.
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "collision_monitor.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/runtime/refusal_counter.hpp"
#include "dtrrt/transport/transport.hpp"
#include "onboard_controller.hpp"
#include "sim_params.hpp"
#include "world.hpp"
#include "writer_binding.hpp"

namespace dtrrt::sim {

class SimNode {
 public:
  static Expected<std::unique_ptr<SimNode>> create(const SimParams& params,
                                                   const transport::TransportOptions& transport);
  /// Runs until a stop is requested; returns the process exit code.
  int run();

 private:
  SimNode(SimParams params, core::RobotLimits limits, World world);
  Expected<void> connect(const transport::TransportOptions& transport);
  void step(double now, double dt);
  void takeInbox(double now);
  void publishScan(double now);
  void monitorStopZone(double now);
  void dropObstacleAhead();
  void publishStatus(double now);
  Expected<void> connectFleet();
  void publishBody(double now);
  void takeOtherRobots();
  std::string summaryJson() const;
  /// This robot's clock: the wall clock, offset by clock_offset_s (a robot whose clock is not synchronised).
  double clock() const { return runtime::wallSeconds() + params_.clock_offset_s; }

  SimParams params_;
  core::RobotLimits limits_;
  World world_;
  OnboardController controller_;
  core::State state_;
  double simStart_ = 0.0;
  CollisionMonitor monitor_;
  std::vector<core::Point2> scanPoints_;  // the last scan, world frame
  double lastIntrusion_ = -1e9;
  std::uint32_t protectiveStops_ = 0;
  std::uint64_t dropsSeen_ = 0;

  // Filled by DDS callbacks, drained by the loop.
  mutable std::mutex inboxMutex_;
  std::optional<TimedTrajectory> inbox_;
  std::string plannerLostReason_;
  WriterBinding<transport::WriterId> binding_;
  std::string ignoredWriterNotice_;  // set when a sample of another writer was ignored
  std::string ignoredWriter_;        // whose: the GUID, for the log
  std::vector<double> latencyMs_;    // trajectory stamp to arrival
  struct HeardBody {
    msgs::dtrrt_msgs::FleetBody body;
    double arrival = 0.0;  // this robot's clock
  };
  std::map<std::string, HeardBody> otherBodies_;  // the fleet's robots but this one, by name
  bool otherBodiesChanged_ = false;
  double lastBodiesTaken_ = -1e9;
  std::vector<Mover> movers_;  // the same, for the collision monitor
  std::string robotId_;  // this robot's name on the fleet topic

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Publisher<msgs::nav_msgs::Odometry>> odomPub_;
  std::unique_ptr<transport::Publisher<msgs::nav_msgs::Odometry>> truthPub_;
  std::unique_ptr<transport::Publisher<msgs::sensor_msgs::LaserScan>> scanPub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::SimStatus>> statusPub_;
  std::unique_ptr<transport::Publisher<msgs::tf2_msgs::TFMessage>> tfPub_;
  std::unique_ptr<transport::Publisher<msgs::tf2_msgs::TFMessage>> tfStaticPub_;
  std::unique_ptr<transport::Subscriber<msgs::dtrrt_msgs::Trajectory>> trajSub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::FleetBody>> bodyPub_;
  std::unique_ptr<transport::Subscriber<msgs::dtrrt_msgs::FleetBody>> bodySub_;

  // What the tests and the summary count.
  ControlMode lastMode_ = ControlMode::Idle;
  int collisions_ = 0;
  bool inCollision_ = false;
  double minClearance_ = 1e9;
  double distance_ = 0.0;
  std::vector<double> jitterUs_;
  double loopSeconds_ = 0.0;  // how long the control loop ran: ticks / this is the rate it held
  std::uint64_t refusedTrajectories_ = 0;
  runtime::RefusalCounter refusals_;  // trajectories refused or ignored, per reason, for the status
};

}  // namespace dtrrt::sim
