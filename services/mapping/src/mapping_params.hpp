// Every parameter of the mapping process, with its default, in one struct.
#pragma once

#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/mapping/obstacle_layer.hpp"
#include "dtrrt/runtime/param_binder.hpp"

namespace dtrrt::mapping {

struct MappingParams {
  std::string map_yaml;  // map_server YAML (required)
  std::string frame_id = "map";
  // "tf": odometry at the scan's stamp composed with tf frame_id -> odom_frame (a localization, REP 105);
  // "odom": odometry alone, its frame taken as the map's; "pose": PoseWithCovarianceStamped (an estimate).
  std::string pose_source = "tf";
  std::string odom_frame = "odom";
  std::string odom_topic = "odom";
  std::string pose_topic = "pose";
  std::string scan_topic = "scan";
  std::string map_topic = "map";
  std::string updates_topic = "map_updates";
  double update_period_s = 0.2;  // map updates are sent at most this often
  int update_history = 64;       // transient-local depth of map_updates, so a restarted subscriber catches up
  double max_pose_age_s = 0.5;   // a scan is used only with a pose received at most this long before it
  double map_republish_period_s = 0.0;  // > 0: also republish the whole merged map this often when it changed
  double sensor_x = 0.0;                // laser pose in the robot frame
  double sensor_y = 0.0;
  double sensor_yaw = 0.0;
  LayerParams layer;
  RegionParams regions;
  std::string log_level = "info";
};

void bindParams(runtime::ParamBinder& binder, MappingParams& p);
// Empty when usable, else every problem found.
Expected<void> validate(const MappingParams& p);

}  // namespace dtrrt::mapping
