#include "mapping_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "dtrrt/core/map_loader.hpp"
#include "dtrrt/runtime/frame_msgs.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "mapping_adapter.hpp"

namespace dtrrt::mapping {

namespace {

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

}  // namespace

MappingNode::MappingNode(MappingParams params, ObstacleLayer layer,
                         std::unique_ptr<transport::Participant> participant)
    : params_(std::move(params)),
      participant_(std::move(participant)),
      load_time_(runtime::wallNow()),
      layer_(std::move(layer)) {}

Expected<std::unique_ptr<MappingNode>> MappingNode::create(const MappingParams& params,
                                                           const transport::TransportOptions& transport) {
  using R = Expected<std::unique_ptr<MappingNode>>;
  auto grid = core::loadMap(params.map_yaml);
  if (!grid) return R::failure("cannot load map " + params.map_yaml + ": " + grid.error());
  auto participant = transport::Participant::create(transport);
  if (!participant) return R::failure("cannot start DDS: " + participant.error());
  auto node = std::make_unique<MappingNode>(params, ObstacleLayer(std::move(grid.value()), params.layer),
                                            std::move(participant.value()));
  if (auto started = node->start(); !started) return R::failure(started.error());
  return node;
}

Expected<void> MappingNode::createEndpoints() {
  auto map_pub = participant_->createPublisher<msgs::nav_msgs::OccupancyGrid>(params_.map_topic,
                                                                              transport::QosProfile::kMap);
  if (!map_pub) {
    return Error{"cannot create map publisher: " + map_pub.error()};
  }
  map_pub_ = std::move(map_pub.value());
  // Updates are reliable and transient-local with some history, so that a subscriber that (re)starts after
  // obstacles were found replays them over the static map instead of missing them for good.
  transport::QosSettings update_qos = transport::qos(transport::QosProfile::kMap);
  update_qos.depth = params_.update_history;
  auto updates_pub =
      participant_->createPublisher<msgs::map_msgs::OccupancyGridUpdate>(params_.updates_topic, update_qos);
  if (!updates_pub) {
    return Error{"cannot create map_updates publisher: " + updates_pub.error()};
  }
  updates_pub_ = std::move(updates_pub.value());
  auto status_pub = participant_->createPublisher<msgs::dtrrt_msgs::NodeStatus>(
      "mapping_status", transport::QosProfile::kSensor);
  if (!status_pub) return Error{"cannot create mapping_status publisher: " + status_pub.error()};
  status_pub_ = std::move(status_pub.value());

  auto scan_sub = participant_->createSubscriber<msgs::sensor_msgs::LaserScan>(
      params_.scan_topic, transport::QosProfile::kSensor, [this](const auto& msg) { onScan(msg); });
  if (!scan_sub) {
    return Error{"cannot create scan subscriber: " + scan_sub.error()};
  }
  scan_sub_ = std::move(scan_sub.value());
  if (params_.pose_source == "tf") {
    auto sub = participant_->createSubscriber<msgs::nav_msgs::Odometry>(
        params_.odom_topic, transport::QosProfile::kSensor, [this](const msgs::nav_msgs::Odometry& msg) {
          auto r = runtime::odometryFromMsg(msg);
          if (!r) {
            refusals_.note("odom", r.error(), "ignored");
            return;
          }
          if (r->frame != params_.odom_frame) {
            refusals_.note("odom", "in frame '" + r->frame + "', expected '" + params_.odom_frame + "'",
                           "ignored");
            return;
          }
          std::lock_guard<std::mutex> lock(mutex_);
          const auto gate = gate_.check(r->state.x, r->state.y, r->state.theta, r->stamp);
          if (!gate.reason.empty()) refusals_.note("odom", gate.reason, "ignored");
          if (gate.accepted()) frames_.addOdometry(r->stamp, r->state);
        });
    if (!sub) return Error{"cannot create odom subscriber: " + sub.error()};
    odom_sub_ = std::move(sub.value());
    auto tf = participant_->createSubscriber<msgs::tf2_msgs::TFMessage>(
        "tf", transport::QosProfile::kSensor, [this](const msgs::tf2_msgs::TFMessage& msg) {
          auto t = runtime::findTransform(msg, params_.frame_id, params_.odom_frame);
          if (!t) return;
          if (!*t) {
            refusals_.note("tf", t->error(), "ignored");
            return;
          }
          std::lock_guard<std::mutex> lock(mutex_);
          frames_.setMapToOdom((*t)->pose, (*t)->stamp);
        });
    if (!tf) return Error{"cannot create tf subscriber: " + tf.error()};
    tf_sub_ = std::move(tf.value());
  } else if (params_.pose_source == "odom") {
    auto sub = participant_->createSubscriber<msgs::nav_msgs::Odometry>(
        params_.odom_topic, transport::QosProfile::kSensor,
        [this](const auto& msg) { onRobotPose(msg.pose.pose, runtime::toSeconds(msg.header.stamp)); });
    if (!sub) {
      return Error{"cannot create odom subscriber: " + sub.error()};
    }
    odom_sub_ = std::move(sub.value());
  } else {
    auto sub = participant_->createSubscriber<msgs::geometry_msgs::PoseWithCovarianceStamped>(
        params_.pose_topic, transport::QosProfile::kSensor,
        [this](const auto& msg) { onRobotPose(msg.pose.pose, runtime::toSeconds(msg.header.stamp)); });
    if (!sub) {
      return Error{"cannot create pose subscriber: " + sub.error()};
    }
    pose_sub_ = std::move(sub.value());
  }
  return {};
}

Expected<void> MappingNode::start() {
  if (auto error = createEndpoints(); !error) {
    return error;
  }
  publishMap();
  const core::OccupancyGrid& g = layer_.geometry();
  spdlog::info("ready: map {}x{} cells at {} m published on {} (pose from {}, scans on {}, updates on {})",
               g.width, g.height, g.resolution, map_pub_->topic(), params_.pose_source, scan_sub_->topic(),
               updates_pub_->topic());
  return {};
}

void MappingNode::onRobotPose(const msgs::geometry_msgs::Pose& pose, double stamp) {
  const auto p = poseOf(pose);
  if (!p) {
    refusals_.note(params_.pose_source, "the robot pose is not finite (or has a zero quaternion)", "ignored");
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  // A scan folded in at a pose the robot cannot have reached would paint obstacles in the wrong place.
  const auto gate = gate_.check(p->x, p->y, p->theta, stamp);
  if (!gate.reason.empty()) refusals_.note(params_.pose_source, gate.reason, "ignored");
  if (!gate.accepted()) return;
  robot_pose_ = p;
  robot_pose_time_ = Clock::now();
}

void MappingNode::onScan(const msgs::sensor_msgs::LaserScan& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (params_.pose_source == "tf") {
    // Where the robot was when the scan was taken: odometry then, placed by the latest map -> odom.
    const auto at = frames_.at(runtime::toSeconds(msg.header.stamp), params_.max_pose_age_s);
    if (!at) {
      ++scans_rejected_;
      refusals_.note("scan",
                     !frames_.mapToOdom() ? "no " + params_.frame_id + " -> " + params_.odom_frame +
                                                " transform yet (tf from a localization)"
                                          : "no odometry within " + std::to_string(params_.max_pose_age_s) +
                                                " s of the scan's stamp",
                     "ignored");
      return;
    }
    robot_pose_ = *at;
    robot_pose_time_ = Clock::now();
  }
  if (!robot_pose_ || Clock::now() - robot_pose_time_ > seconds(params_.max_pose_age_s)) {
    ++scans_rejected_;
    refusals_.note("scan",
                   "no robot pose received in the last " + std::to_string(params_.max_pose_age_s) + " s on " +
                       params_.pose_source,
                   "ignored");
    return;
  }
  const core::Pose2 mount{params_.sensor_x, params_.sensor_y, params_.sensor_yaw};
  const ScanResult result = layer_.addScan(toScan(msg), sensorPose(*robot_pose_, mount));
  if (result.status != ScanStatus::kOk) {
    ++scans_rejected_;
    refusals_.note("scan", toString(result.status), "ignored");
    return;
  }
  // NaN is an invalid measurement (REP 117); +inf, no return, is not. The beam is skipped either way.
  const auto nans =
      std::count_if(msg.ranges.begin(), msg.ranges.end(), [](float r) { return std::isnan(r); });
  if (nans > 0) {
    refusals_.note("scan",
                   "ranges: " + std::to_string(nans) + " of " + std::to_string(msg.ranges.size()) +
                       " readings are NaN (those beams are skipped)",
                   "partly ignored");
  }
  ++scans_used_;
  if (result.cells_changed > 0) {
    map_dirty_ = true;
  }
}

void MappingNode::publishMap() {
  msgs::nav_msgs::OccupancyGrid msg;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    msg = toMapMessage(layer_, params_.frame_id, load_time_);
    map_dirty_ = false;
  }
  if (auto status = map_pub_->publish(msg); !status) {
    spdlog::error("publishing the map failed: {}", status.error());
  }
}

void MappingNode::publishChanges() {
  std::vector<GridPatch> patches;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!layer_.hasChanges()) {
      return;
    }
    patches = layer_.takeChangedRegions(params_.regions);
  }
  for (const auto& patch : patches) {
    const auto status = updates_pub_->publish(toUpdateMessage(patch, params_.frame_id));
    if (!status) {
      spdlog::error("publishing a map update failed: {}", status.error());
      continue;
    }
    ++updates_sent_;
    spdlog::debug("map update x={} y={} {}x{}", patch.box.x, patch.box.y, patch.box.width, patch.box.height);
  }
}

void MappingNode::publishStatus() {
  msgs::dtrrt_msgs::NodeStatus s;
  s.header.stamp = runtime::wallNow();
  s.header.frame_id = params_.frame_id;
  s.node = "mapping";
  s.refused_inputs = refusals_.total();
  s.last_refusal = refusals_.last().substr(0, 255);
  s.refusals = refusals_.counts();
  if (auto st = status_pub_->publish(s); !st) spdlog::warn("mapping_status not sent: {}", st.error());
}

int MappingNode::run() {
  auto next_update = Clock::now();
  auto next_map = Clock::now() + seconds(params_.map_republish_period_s);
  auto next_stats = Clock::now() + std::chrono::seconds(10);
  auto next_status = Clock::now();
  while (runtime::sleepUntil(next_update += seconds(params_.update_period_s))) {
    publishChanges();
    const auto now = Clock::now();
    if (params_.map_republish_period_s > 0.0 && now >= next_map) {
      next_map = now + seconds(params_.map_republish_period_s);
      bool dirty = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        dirty = map_dirty_;
      }
      if (dirty) {
        publishMap();
      }
    }
    if (now >= next_status) {
      next_status = now + std::chrono::seconds(1);
      publishStatus();
    }
    if (now >= next_stats) {
      next_stats = now + std::chrono::seconds(10);
      std::lock_guard<std::mutex> lock(mutex_);
      spdlog::info("scans used {}, rejected {}; map updates sent {}", scans_used_, scans_rejected_,
                   updates_sent_);
    }
    // After a long stall (suspended process), do not try to catch up with a burst of batches.
    if (next_update < now) {
      next_update = now;
    }
  }
  spdlog::info("stopped");
  return 0;
}

}  // namespace dtrrt::mapping
