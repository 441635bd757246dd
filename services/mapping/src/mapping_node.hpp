// The mapping process: publishes the static map, folds scans into the obstacle layer, publishes the changes.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dtrrt/core/frames.hpp"
#include "dtrrt/core/types.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/mapping/obstacle_layer.hpp"
#include "dtrrt/runtime/motion_gate.hpp"
#include "dtrrt/runtime/refusal_counter.hpp"
#include "dtrrt/transport/transport.hpp"
#include "mapping_params.hpp"

namespace dtrrt::mapping {

class MappingNode {
 public:
  /// Loads the map, joins DDS, creates the endpoints and publishes the map.
  static Expected<std::unique_ptr<MappingNode>> create(const MappingParams& params,
                                                       const transport::TransportOptions& transport);
  MappingNode(MappingParams params, ObstacleLayer layer, std::unique_ptr<transport::Participant> participant);

  // Creates the endpoints and publishes the map. Returns an error message, empty on success.
  Expected<void> start();
  // Publishes update batches until a stop is requested; the exit code.
  int run();

 private:
  using Clock = std::chrono::steady_clock;

  Expected<void> createEndpoints();
  void onRobotPose(const msgs::geometry_msgs::Pose& pose, double stamp);
  void onScan(const msgs::sensor_msgs::LaserScan& msg);
  void publishChanges();
  void publishMap();
  void publishStatus();

  MappingParams params_;
  std::unique_ptr<transport::Participant> participant_;
  msgs::builtin_interfaces::Time load_time_;

  std::mutex mutex_;  // guards everything below: DDS callbacks and the main loop both use it
  ObstacleLayer layer_;
  std::optional<core::Pose2> robot_pose_;
  core::FrameChain frames_;  // pose_source tf: odometry and map -> odom
  runtime::MotionGate gate_;
  Clock::time_point robot_pose_time_;
  bool map_dirty_ = false;  // changed since the whole map was last published
  std::uint64_t scans_used_ = 0;
  std::uint64_t scans_rejected_ = 0;
  std::uint64_t updates_sent_ = 0;

  runtime::RefusalCounter refusals_;  // inputs ignored, per input and reason, for mapping_status
  std::unique_ptr<transport::Publisher<msgs::nav_msgs::OccupancyGrid>> map_pub_;
  std::unique_ptr<transport::Publisher<msgs::map_msgs::OccupancyGridUpdate>> updates_pub_;
  std::unique_ptr<transport::Publisher<msgs::dtrrt_msgs::NodeStatus>> status_pub_;
  std::unique_ptr<transport::Subscriber<msgs::sensor_msgs::LaserScan>> scan_sub_;
  std::unique_ptr<transport::Subscriber<msgs::nav_msgs::Odometry>> odom_sub_;
  std::unique_ptr<transport::Subscriber<msgs::geometry_msgs::PoseWithCovarianceStamped>> pose_sub_;
  std::unique_ptr<transport::Subscriber<msgs::tf2_msgs::TFMessage>> tf_sub_;
};

}  // namespace dtrrt::mapping
