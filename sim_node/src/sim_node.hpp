#pragma once
// The robot simulator process: the world and a base like a real one. It takes cmd_vel, moves the base
// through its limiter, lag and delay (base_model.hpp), and publishes what a real base and laser publish
// (drifting wheel odometry, tf odom -> base_link, the scan), plus the truth, for judging runs only
// (ground_truth, sim_status).
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "base_model.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/runtime/refusal_counter.hpp"
#include "dtrrt/transport/transport.hpp"
#include "sim_params.hpp"
#include "world.hpp"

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
  Expected<void> connectCommands();
  void step(double now, double dt);
  void takeCommands(double now);
  void publishScan(double now);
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
  BaseModel base_;
  double simStart_ = 0.0;
  std::uint64_t dropsSeen_ = 0;

  // Filled by DDS callbacks, drained by the loop.
  mutable std::mutex inboxMutex_;
  struct Command {
    core::Velocity cmd;
    double arrival = 0.0;
    double stamp = -1.0;  // < 0: a Twist
  };
  std::vector<Command> commands_;
  struct HeardBody {
    msgs::dtrrt_msgs::FleetBody body;
    double arrival = 0.0;  // this robot's clock
  };
  std::map<std::string, HeardBody> otherBodies_;  // the fleet's robots but this one, by name
  bool otherBodiesChanged_ = false;
  double lastBodiesTaken_ = -1e9;
  std::string robotId_;  // this robot's name on the fleet topic

  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Publisher<msgs::nav_msgs::Odometry>> odomPub_;
  std::unique_ptr<transport::Publisher<msgs::nav_msgs::Odometry>> truthPub_;
  std::unique_ptr<transport::Publisher<msgs::sensor_msgs::LaserScan>> scanPub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::SimStatus>> statusPub_;
  std::unique_ptr<transport::Publisher<msgs::tf2_msgs::TFMessage>> tfPub_;
  std::unique_ptr<transport::Publisher<msgs::tf2_msgs::TFMessage>> tfStaticPub_;
  std::unique_ptr<transport::Subscriber<msgs::geometry_msgs::Twist>> twistSub_;
  std::unique_ptr<transport::Subscriber<msgs::geometry_msgs::TwistStamped>> twistStampedSub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::FleetBody>> bodyPub_;
  std::unique_ptr<transport::Subscriber<msgs::dtrrt_msgs::FleetBody>> bodySub_;

  // What the tests and the summary count.
  int collisions_ = 0;
  bool inCollision_ = false;
  double minClearance_ = 1e9;
  double distance_ = 0.0;
  std::vector<double> jitterUs_;
  double loopSeconds_ = 0.0;          // how long the loop ran: ticks / this is the rate it held
  runtime::RefusalCounter refusals_;  // commands and bodies refused, per reason
};

}  // namespace dtrrt::sim
