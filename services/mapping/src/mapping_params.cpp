#include "mapping_params.hpp"

#include <cmath>
#include <sstream>

namespace dtrrt::mapping {

void bindParams(runtime::ParamBinder& b, MappingParams& p) {
  b.add("map", p.map_yaml, "map_server map YAML file", "--map");
  b.add("frame_id", p.frame_id, "frame of the published map");
  b.add("pose_source", p.pose_source,
        "robot pose from 'tf' (odometry composed with tf frame_id -> odom_frame), 'odom' (odometry alone, in "
        "the "
        "map's frame) or 'pose' (the estimate)");
  b.add("odom_frame", p.odom_frame, "Odometry's frame (pose_source tf)");
  b.add("topics.odom", p.odom_topic, "odometry topic");
  b.add("topics.pose", p.pose_topic, "pose estimate topic");
  b.add("topics.scan", p.scan_topic, "laser scan topic");
  b.add("topics.map", p.map_topic, "map topic");
  b.add("topics.map_updates", p.updates_topic, "map updates topic");
  b.add("update_period_s", p.update_period_s, "minimum time between map update batches, s");
  b.add("update_history", p.update_history, "map_updates kept for late joiners (transient-local depth)");
  b.add("max_pose_age_s", p.max_pose_age_s, "drop scans whose latest pose is older than this, s");
  b.add("map_republish_period_s", p.map_republish_period_s,
        "republish the merged map this often if changed (0: never)");
  b.add("sensor.x", p.sensor_x, "laser x in the robot frame, m");
  b.add("sensor.y", p.sensor_y, "laser y in the robot frame, m");
  b.add("sensor.yaw", p.sensor_yaw, "laser yaw in the robot frame, rad");
  b.add("layer.hits_to_mark", p.layer.hits_to_mark, "scans that must see a cell before it is marked");
  b.add("layer.max_evidence", p.layer.max_evidence, "cap of a cell's evidence (scans to clear at most)");
  b.add("layer.static_occupied_min", p.layer.static_occupied_min, "static cell value counted as obstacle");
  b.add("layer.static_margin_m", p.layer.static_margin_m,
        "hits this close to a static obstacle are that obstacle (the localization's error), m");
  b.add("layer.max_clear_range", p.layer.max_clear_range, "free space is cleared up to this range, m");
  b.add("layer.max_mark_range", p.layer.max_mark_range, "returns farther than this mark nothing, m");
  b.add("layer.max_beams", p.layer.max_beams, "scans with more beams are rejected");
  b.add("regions.tile_cells", p.regions.tile_cells, "tile size for grouping changed cells");
  b.add("regions.max_regions", p.regions.max_regions, "at most this many updates per batch");
  b.add("regions.merge_slack_cells", p.regions.merge_slack_cells,
        "merge boxes when that adds at most this many cells");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
}

Expected<void> validate(const MappingParams& p) {
  std::ostringstream os;
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (p.map_yaml.empty()) {
    os << "map is required (--map FILE); ";
  }
  if (p.pose_source != "tf" && p.pose_source != "odom" && p.pose_source != "pose") {
    os << "pose_source must be 'tf', 'odom' or 'pose'; ";
  }
  if (!positive(p.update_period_s)) {
    os << "update_period_s must be > 0; ";
  }
  if (p.update_history < 1 || p.update_history > 1000) {
    os << "update_history must be in [1, 1000]; ";
  }
  if (!positive(p.max_pose_age_s)) {
    os << "max_pose_age_s must be > 0; ";
  }
  if (!std::isfinite(p.map_republish_period_s) || p.map_republish_period_s < 0.0) {
    os << "map_republish_period_s must be >= 0; ";
  }
  if (!std::isfinite(p.sensor_x) || !std::isfinite(p.sensor_y) || !std::isfinite(p.sensor_yaw)) {
    os << "sensor pose must be finite; ";
  }
  if (p.layer.hits_to_mark < 1 || p.layer.hits_to_mark > 255) {
    os << "layer.hits_to_mark must be in [1, 255]; ";
  }
  if (p.layer.max_evidence < p.layer.hits_to_mark || p.layer.max_evidence > 255) {
    os << "layer.max_evidence must be in [hits_to_mark, 255]; ";
  }
  if (p.layer.static_occupied_min < 1 || p.layer.static_occupied_min > 100) {
    os << "layer.static_occupied_min must be in [1, 100]; ";
  }
  if (!(p.layer.max_clear_range > 0.0)) {
    os << "layer.max_clear_range must be > 0; ";
  }
  if (p.layer.max_beams < 1) {
    os << "layer.max_beams must be >= 1; ";
  }
  if (p.regions.tile_cells < 1 || p.regions.max_regions < 1 || p.regions.merge_slack_cells < 0) {
    os << "regions: tile_cells and max_regions must be >= 1, merge_slack_cells >= 0; ";
  }
  return failIfAny(os.str());
}

}  // namespace dtrrt::mapping
