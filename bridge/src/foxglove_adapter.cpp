#include "foxglove_adapter.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "dtrrt/runtime/node_runtime.hpp"
#include "foxglove/FrameTransform.pb.h"
#include "foxglove/Grid.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/PoseInFrame.pb.h"
#include "foxglove/PosesInFrame.pb.h"
#include "foxglove/SceneUpdate.pb.h"

namespace dtrrt::bridge {
namespace {

using nlohmann::json;

void setStamp(google::protobuf::Timestamp* out, const msgs::builtin_interfaces::Time& t) {
  out->set_seconds(t.sec);
  out->set_nanos(static_cast<std::int32_t>(t.nanosec));
}

void setPose(foxglove::Pose* out, const msgs::geometry_msgs::Pose& p) {
  out->mutable_position()->set_x(p.position.x);
  out->mutable_position()->set_y(p.position.y);
  out->mutable_position()->set_z(p.position.z);
  out->mutable_orientation()->set_x(p.orientation.x);
  out->mutable_orientation()->set_y(p.orientation.y);
  out->mutable_orientation()->set_z(p.orientation.z);
  out->mutable_orientation()->set_w(p.orientation.w);
}

void setPlanarPose(foxglove::Pose* out, double x, double y, double yaw) {
  msgs::geometry_msgs::Pose p;
  p.position.x = x;
  p.position.y = y;
  p.orientation = runtime::quaternionFromYaw(yaw);
  setPose(out, p);
}

template <typename Proto>
std::string serialized(const Proto& m) {
  std::string out;
  m.SerializeToString(&out);
  return out;
}

// The trees are tens of thousands of points: built as Point3 messages they took 20 ms to encode (one
// allocation each), so their points are written in wire format directly. Everything around them is built with
// the generated classes, and protobuf's rule that concatenated encodings merge joins the two.
void appendVarint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out += static_cast<char>((v & 0x7f) | 0x80);
    v >>= 7;
  }
  out += static_cast<char>(v);
}

void appendTag(std::string& out, int field, int wireType) {
  appendVarint(out, (static_cast<std::uint64_t>(field) << 3) | static_cast<std::uint64_t>(wireType));
}

void appendLengthDelimited(std::string& out, int field, std::string_view bytes) {
  appendTag(out, field, 2);
  appendVarint(out, bytes.size());
  out.append(bytes);
}

void appendDouble(std::string& out, int field, double v) {
  appendTag(out, field, 1);
  char bytes[8];
  std::memcpy(bytes, &v, 8);  // little-endian, as protobuf's fixed64 (x86 and ARM are both little-endian)
  out.append(bytes, 8);
}

// One LinePrimitive.points entry: Point3 {x, y} (z = 0 is proto3's default and not written).
constexpr std::size_t kPointBytes = 2 + 2 * 9;
void appendPoint(std::string& out, double x, double y) {
  appendTag(out, foxglove::LinePrimitive::kPointsFieldNumber, 2);
  appendVarint(out, 2 * 9);
  appendDouble(out, foxglove::Point3::kXFieldNumber, x);
  appendDouble(out, foxglove::Point3::kYFieldNumber, y);
}

void appendSegment(std::string& out, double x0, double y0, double x1, double y1) {
  appendPoint(out, x0, y0);
  appendPoint(out, x1, y1);
}

// A LINE_LIST LinePrimitive around points already in wire format.
std::string lineList(const std::string& points, double r, double g, double b, double thickness) {
  foxglove::LinePrimitive line;
  line.set_type(foxglove::LinePrimitive::LINE_LIST);
  line.set_thickness(thickness);
  line.set_scale_invariant(true);  // in pixels: a tree stays readable at any zoom
  line.mutable_pose()->mutable_orientation()->set_w(1.0);
  auto* c = line.mutable_color();
  c->set_r(r);
  c->set_g(g);
  c->set_b(b);
  c->set_a(0.8);
  return serialized(line) + points;
}

std::string sceneEntity(const msgs::builtin_interfaces::Time& stamp, const std::string& frame, const char* id,
                        const std::string& line) {
  foxglove::SceneEntity e;
  setStamp(e.mutable_timestamp(), stamp);
  e.set_frame_id(frame);
  e.set_id(id);
  std::string out = serialized(e);
  appendLengthDelimited(out, foxglove::SceneEntity::kLinesFieldNumber, line);
  return out;
}

// The goal's fields, from whichever encoding the client used.
struct GoalFields {
  std::string frameId;
  double x = 0, y = 0, z = 0;
  msgs::geometry_msgs::Quaternion q;
};

Expected<double> number(const json& j, const std::string& path) {
  const json* at = &j;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    const std::string key = path.substr(start, dot - start);
    if (!at->is_object() || !at->contains(key)) return Error{"goal: '" + path + "' is missing"};
    at = &at->at(key);
    start = dot + 1;
  }
  if (!at->is_number()) return Error{"goal: '" + path + "' is not a number (" + at->dump() + ")"};
  return at->get<double>();
}

Expected<GoalFields> goalFromJson(std::string_view payload, bool poseStamped) {
  const json j = json::parse(payload, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Error{"goal: the payload is not a JSON object"};
  GoalFields g;
  // PoseStamped keeps its frame in the header, PoseInFrame at the top.
  const json* frameHolder = poseStamped ? (j.contains("header") ? &j.at("header") : nullptr) : &j;
  if (frameHolder && frameHolder->is_object() && frameHolder->contains("frame_id")) {
    if (!frameHolder->at("frame_id").is_string()) return Error{"goal: 'frame_id' is not a string"};
    g.frameId = frameHolder->at("frame_id").get<std::string>();
  }
  auto x = number(j, "pose.position.x");
  if (!x) return Error{x.error()};
  auto y = number(j, "pose.position.y");
  if (!y) return Error{y.error()};
  g.x = *x;
  g.y = *y;
  if (auto z = number(j, "pose.position.z")) g.z = *z;
  // No orientation is the identity, as rviz2 would have it; a partial one is an error.
  if (j.at("pose").contains("orientation")) {
    double* targets[] = {&g.q.x, &g.q.y, &g.q.z, &g.q.w};
    const char* names[] = {"pose.orientation.x", "pose.orientation.y", "pose.orientation.z",
                           "pose.orientation.w"};
    for (int i = 0; i < 4; ++i) {
      auto v = number(j, names[i]);
      if (!v) return Error{v.error()};
      *targets[i] = *v;
    }
  }
  return g;
}

Expected<GoalFields> goalFromProtobuf(std::string_view payload) {
  foxglove::PoseInFrame m;
  if (!m.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
    return Error{"goal: the payload is not a foxglove.PoseInFrame (protobuf decoding failed)"};
  }
  GoalFields g;
  g.frameId = m.frame_id();
  g.x = m.pose().position().x();
  g.y = m.pose().position().y();
  g.z = m.pose().position().z();
  g.q = {m.pose().orientation().x(), m.pose().orientation().y(), m.pose().orientation().z(),
         m.pose().orientation().w()};
  if (!m.pose().has_orientation()) g.q = {0, 0, 0, 1};
  return g;
}

}  // namespace

MapExtent extentOf(const msgs::nav_msgs::OccupancyGrid& map) {
  MapExtent e;
  e.frameId = map.header.frame_id.empty() ? "map" : map.header.frame_id;
  e.originX = map.info.origin.position.x;
  e.originY = map.info.origin.position.y;
  e.width = map.info.width * static_cast<double>(map.info.resolution);
  e.height = map.info.height * static_cast<double>(map.info.resolution);
  return e;
}

Expected<void> patchMap(msgs::nav_msgs::OccupancyGrid& map, const msgs::map_msgs::OccupancyGridUpdate& u) {
  if (std::uint64_t{u.width} * u.height != u.data.size()) {
    return Error{"map update: width " + std::to_string(u.width) + " x height " + std::to_string(u.height) +
                 " does not match its " + std::to_string(u.data.size()) + " cells"};
  }
  if (u.x < 0 || u.y < 0 || std::uint64_t(u.x) + u.width > map.info.width ||
      std::uint64_t(u.y) + u.height > map.info.height) {
    return Error{"map update: the patch at (" + std::to_string(u.x) + ", " + std::to_string(u.y) + ") of " +
                 std::to_string(u.width) + " x " + std::to_string(u.height) + " is outside the " +
                 std::to_string(map.info.width) + " x " + std::to_string(map.info.height) + " map"};
  }
  for (std::uint32_t row = 0; row < u.height; ++row) {
    const auto* from = u.data.data() + std::size_t{row} * u.width;
    auto* to = map.data.data() + (std::size_t(u.y) + row) * map.info.width + std::size_t(u.x);
    std::copy(from, from + u.width, to);
  }
  return {};
}

std::string gridMessage(const msgs::nav_msgs::OccupancyGrid& map) {
  foxglove::Grid g;
  setStamp(g.mutable_timestamp(), map.header.stamp);
  g.set_frame_id(map.header.frame_id.empty() ? "map" : map.header.frame_id);
  setPose(g.mutable_pose(), map.info.origin);
  g.set_column_count(map.info.width);
  g.mutable_cell_size()->set_x(map.info.resolution);
  g.mutable_cell_size()->set_y(map.info.resolution);
  g.set_row_stride(map.info.width);
  g.set_cell_stride(1);
  auto* field = g.add_fields();
  field->set_name("occupancy");
  field->set_offset(0);
  field->set_type(foxglove::PackedElementField::INT8);
  g.set_data(reinterpret_cast<const char*>(map.data.data()), map.data.size());
  return serialized(g);
}

std::string frameTransformMessage(const msgs::geometry_msgs::PoseWithCovarianceStamped& pose,
                                  const std::string& childFrame) {
  foxglove::FrameTransform t;
  setStamp(t.mutable_timestamp(), pose.header.stamp);
  t.set_parent_frame_id(pose.header.frame_id.empty() ? "map" : pose.header.frame_id);
  t.set_child_frame_id(childFrame);
  const auto& p = pose.pose.pose;
  t.mutable_translation()->set_x(p.position.x);
  t.mutable_translation()->set_y(p.position.y);
  t.mutable_translation()->set_z(p.position.z);
  t.mutable_rotation()->set_x(p.orientation.x);
  t.mutable_rotation()->set_y(p.orientation.y);
  t.mutable_rotation()->set_z(p.orientation.z);
  t.mutable_rotation()->set_w(p.orientation.w);
  return serialized(t);
}

std::string poseInFrameMessage(const msgs::geometry_msgs::PoseWithCovarianceStamped& pose) {
  foxglove::PoseInFrame m;
  setStamp(m.mutable_timestamp(), pose.header.stamp);
  m.set_frame_id(pose.header.frame_id.empty() ? "map" : pose.header.frame_id);
  setPose(m.mutable_pose(), pose.pose.pose);
  return serialized(m);
}

std::string trajectoryMessage(const msgs::dtrrt_msgs::Trajectory& trajectory, const std::string& frameId) {
  foxglove::PosesInFrame m;
  setStamp(m.mutable_timestamp(), trajectory.header.stamp);
  m.set_frame_id(trajectory.header.frame_id.empty() ? frameId : trajectory.header.frame_id);
  for (const auto& p : trajectory.points) setPlanarPose(m.add_poses(), p.x, p.y, p.theta);
  return serialized(m);
}

std::string pathMessage(const msgs::nav_msgs::Path& path) {
  foxglove::PosesInFrame m;
  setStamp(m.mutable_timestamp(), path.header.stamp);
  m.set_frame_id(path.header.frame_id.empty() ? "map" : path.header.frame_id);
  for (const auto& p : path.poses) setPose(m.add_poses(), p.pose);
  return serialized(m);
}

std::string treesMessage(const msgs::dtrrt_msgs::PlannerTrees& trees, const std::string& frameId,
                         std::size_t maxPoints) {
  std::size_t budget = maxPoints;
  std::string workspace, state;  // the Point3 fields of each line list, in wire format
  workspace.reserve(std::min(budget, 2 * trees.workspace_nodes.size()) * kPointBytes);
  const auto& w = trees.workspace_nodes;
  for (const auto& n : w) {
    if (budget < 2) break;
    if (n.parent < 0 || static_cast<std::size_t>(n.parent) >= w.size()) continue;
    appendSegment(workspace, w[n.parent].x, w[n.parent].y, n.x, n.y);
    budget -= 2;
  }
  const auto& s = trees.state_nodes;
  const auto& pts = trees.edge_points;
  state.reserve(std::min(budget, 2 * (pts.size() + s.size())) * kPointBytes);
  for (const auto& n : s) {
    if (budget < 2) break;
    if (n.parent < 0 || static_cast<std::size_t>(n.parent) >= s.size()) continue;
    const std::size_t begin = n.edge_begin;
    const std::size_t end = std::min<std::size_t>(pts.size(), begin + n.edge_count);
    if (n.edge_count < 2 || begin >= end) {  // not sent: the chord from the parent
      appendSegment(state, s[n.parent].x, s[n.parent].y, n.x, n.y);
      budget -= 2;
      continue;
    }
    for (std::size_t k = begin + 1; k < end && budget >= 2; ++k, budget -= 2) {
      appendSegment(state, pts[k - 1].x, pts[k - 1].y, pts[k].x, pts[k].y);
    }
  }
  const std::string frame = trees.header.frame_id.empty() ? frameId : trees.header.frame_id;
  std::string out;
  appendLengthDelimited(
      out, foxglove::SceneUpdate::kEntitiesFieldNumber,
      sceneEntity(trees.header.stamp, frame, "workspace_tree", lineList(workspace, 0.1, 0.6, 0.2, 1.0)));
  appendLengthDelimited(
      out, foxglove::SceneUpdate::kEntitiesFieldNumber,
      sceneEntity(trees.header.stamp, frame, "state_tree", lineList(state, 0.15, 0.35, 0.9, 1.5)));
  return out;
}

std::string laserScanMessage(const msgs::sensor_msgs::LaserScan& scan, const std::string& robotFrame,
                             const msgs::geometry_msgs::Transform& mount) {
  foxglove::LaserScan m;
  setStamp(m.mutable_timestamp(), scan.header.stamp);
  m.set_frame_id(robotFrame);
  msgs::geometry_msgs::Pose at;
  at.position.x = mount.translation.x;
  at.position.y = mount.translation.y;
  at.position.z = mount.translation.z;
  at.orientation = mount.rotation;
  setPose(m.mutable_pose(), at);
  m.set_start_angle(scan.angle_min);
  // Foxglove spaces the readings evenly from start to end, inclusive, as ROS does with angle_increment.
  m.set_end_angle(scan.ranges.size() > 1
                      ? scan.angle_min + scan.angle_increment * static_cast<double>(scan.ranges.size() - 1)
                      : scan.angle_max);
  const double inf = std::numeric_limits<double>::infinity();
  for (float r : scan.ranges) {
    m.add_ranges(std::isfinite(r) && r >= scan.range_min && r <= scan.range_max ? double(r) : inf);
  }
  for (float i : scan.intensities) m.add_intensities(i);
  return serialized(m);
}

std::string plannerStatusJson(const msgs::dtrrt_msgs::PlannerStatus& s) {
  static const char* kNames[] = {"idle",    "planning",     "path found",    "partial", "goal reached",
                                 "no path", "invalid goal", "invalid start", "no map",  "error"};
  const char* name = s.status < std::size(kNames) ? kNames[s.status] : "unknown";
  return json{{"status", name},
              {"status_code", s.status},
              {"reason", s.reason},
              {"goal_reached", s.goal_reached},
              {"plan_time_s", s.plan_time_s},
              {"best_cost_s", s.best_cost_s},
              {"cpu_percent", s.cpu_percent},
              {"growth_budget_s", s.growth_budget_s},
              {"elapsed_s", s.elapsed_s},
              {"iterations", s.iterations},
              {"replans", s.replans},
              {"workspace_nodes", s.workspace_nodes},
              {"state_nodes", s.state_nodes},
              {"refused_inputs", s.refused_inputs},
              {"last_refusal", s.last_refusal},
              {"refused_goal_reason", s.refused_goal_reason}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string simStatusJson(const msgs::dtrrt_msgs::SimStatus& s) {
  auto finite = [](double v, double otherwise) { return std::isfinite(v) ? v : otherwise; };
  return json{{"collisions", s.collisions},
              {"v", finite(s.v, 0.0)},
              {"omega", finite(s.omega, 0.0)},
              {"min_clearance", finite(s.min_clearance, -1.0)},
              {"odom_error_m", finite(s.odom_error_m, -1.0)},
              {"timed_out", s.timed_out},
              {"commands", s.commands}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string controllerStatusJson(const msgs::dtrrt_msgs::ControllerStatus& s) {
  static const char* kModes[] = {"idle", "tracking", "braking", "stopped"};
  auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
  return json{{"mode", s.mode < std::size(kModes) ? kModes[s.mode] : "unknown"},
              {"reason", s.reason},
              {"protective_stop", s.protective_stop},
              {"protective_stops", s.protective_stops},
              {"base_fault", s.base_fault},
              {"cmd_v", finite(s.cmd_v)},
              {"cmd_omega", finite(s.cmd_omega)},
              {"cross_track_error", finite(s.cross_track_error)},
              {"along_track_error", finite(s.along_track_error)},
              {"clock_offset_s", finite(s.clock_offset_s)},
              {"clock_skewed", s.clock_skewed},
              {"refused_trajectories", s.refused_trajectories},
              {"last_refusal", s.last_refusal}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

Expected<msgs::geometry_msgs::PoseStamped> goalFromClient(const ClientPublish& message,
                                                          const std::optional<MapExtent>& map) {
  const auto& ch = message.channel;
  Expected<GoalFields> fields = Error{""};
  if (ch.schemaName == "foxglove.PoseInFrame" && ch.encoding == "json") {
    fields = goalFromJson(message.payload, false);
  } else if (ch.schemaName == "foxglove.PoseInFrame" && ch.encoding == "protobuf") {
    fields = goalFromProtobuf(message.payload);
  } else if ((ch.schemaName == "geometry_msgs/msg/PoseStamped" ||
              ch.schemaName == "geometry_msgs/PoseStamped") &&
             ch.encoding == "json") {
    fields = goalFromJson(message.payload, true);
  } else {
    return Error{
        "goal: schema '" + ch.schemaName + "' in " + ch.encoding +
        " is not taken; send foxglove.PoseInFrame (json or protobuf) or geometry_msgs/msg/PoseStamped "
        "(json)"};
  }
  if (!fields) return Error{fields.error()};
  const GoalFields& g = *fields;
  if (!std::isfinite(g.x) || !std::isfinite(g.y) || !std::isfinite(g.z)) {
    return Error{"goal: the position is not finite (" + std::to_string(g.x) + ", " + std::to_string(g.y) +
                 ")"};
  }
  msgs::geometry_msgs::PoseStamped out;
  out.pose.orientation = g.q;
  auto yaw = runtime::unitYaw(g.q);
  if (!yaw) return Error{"goal: orientation: " + yaw.error()};
  const std::string mapFrame = map ? map->frameId : "map";
  if (!g.frameId.empty() && g.frameId != mapFrame) {
    return Error{"goal: frame_id '" + g.frameId + "' is not the map's frame '" + mapFrame + "'"};
  }
  if (map && (g.x < map->originX || g.y < map->originY || g.x > map->originX + map->width ||
              g.y > map->originY + map->height)) {
    return Error{"goal: (" + std::to_string(g.x) + ", " + std::to_string(g.y) +
                 ") is outside the map, which spans [" + std::to_string(map->originX) + ", " +
                 std::to_string(map->originX + map->width) + "] x [" + std::to_string(map->originY) + ", " +
                 std::to_string(map->originY + map->height) + "]"};
  }
  out.header.frame_id = mapFrame;
  out.header.stamp = runtime::wallNow();
  out.pose.position.x = g.x;
  out.pose.position.y = g.y;
  out.pose.orientation = runtime::quaternionFromYaw(*yaw);
  return out;
}

}  // namespace dtrrt::bridge
