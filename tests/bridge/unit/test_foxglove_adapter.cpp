// DDS samples to Foxglove messages and clients' goals to goal_pose, decoded back with the schemas the
// channels send, and checked against the field numbers Foxglove publishes.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "channels.hpp"
#include "embedded_files.hpp"
#include "foxglove/Grid.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/PoseInFrame.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "foxglove_adapter.hpp"

namespace dtrrt::bridge {
namespace {

namespace gp = google::protobuf;

std::string unbase64(const std::string& in) {
  std::string out;
  int bits = 0;
  unsigned buffer = 0;
  for (char c : in) {
    const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* at = std::strchr(table, c);
    if (c == '=' || !at) break;
    buffer = (buffer << 6) | unsigned(at - table);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xff);
    }
  }
  return out;
}

// The pool a viewer builds from a channel's advertised schema.
const gp::Descriptor* advertised(Channel ch, gp::DescriptorPool& pool) {
  const ChannelSpec* spec = findChannel(static_cast<std::uint32_t>(ch));
  EXPECT_NE(spec, nullptr);
  gp::FileDescriptorSet set;
  EXPECT_TRUE(set.ParseFromString(unbase64(spec->schema)));
  for (const auto& file : set.file()) EXPECT_NE(pool.BuildFile(file), nullptr) << file.name();
  return pool.FindMessageTypeByName(spec->schemaName);
}

int number(const gp::Descriptor* d, const char* field) {
  const auto* f = d ? d->FindFieldByName(field) : nullptr;
  return f ? f->number() : -1;
}

TEST(Schemas, EveryProtobufChannelAdvertisesItsSchemaWithImports) {
  for (const auto& spec : channelSpecs()) {
    if (spec.encoding != "protobuf") continue;
    gp::DescriptorPool pool;
    EXPECT_NE(advertised(static_cast<Channel>(spec.id), pool), nullptr)
        << spec.topic << " " << spec.schemaName;
  }
}

// Field numbers as Foxglove's schemas have them: a panel decodes by number with the schema we send.
TEST(Schemas, FieldNumbersAreFoxglovesOwn) {
  gp::DescriptorPool grid;
  const auto* g = advertised(Channel::kMap, grid);
  EXPECT_EQ(number(g, "column_count"), 4);
  EXPECT_EQ(number(g, "cell_size"), 5);
  EXPECT_EQ(number(g, "row_stride"), 6);
  EXPECT_EQ(number(g, "data"), 9);
  gp::DescriptorPool scan;
  const auto* s = advertised(Channel::kScan, scan);
  EXPECT_EQ(number(s, "start_angle"), 4);
  EXPECT_EQ(number(s, "ranges"), 6);
  gp::DescriptorPool scene;
  const auto* u = advertised(Channel::kTrees, scene);
  EXPECT_EQ(number(u, "entities"), 2);
  const auto* entity = scene.FindMessageTypeByName("foxglove.SceneEntity");
  EXPECT_EQ(number(entity, "lines"), 11);
  const auto* line = scene.FindEnumTypeByName("foxglove.LinePrimitive.Type");
  ASSERT_NE(line, nullptr);
  EXPECT_EQ(line->FindValueByName("LINE_LIST")->number(), 2);
  gp::DescriptorPool tf;
  const auto* t = advertised(Channel::kTf, tf);
  EXPECT_EQ(number(t, "parent_frame_id"), 2);
  EXPECT_EQ(number(t, "child_frame_id"), 3);
}

msgs::nav_msgs::OccupancyGrid smallMap() {
  msgs::nav_msgs::OccupancyGrid m;
  m.header.frame_id = "map";
  m.info.width = 4;
  m.info.height = 3;
  m.info.resolution = 0.5f;
  m.info.origin.position.x = -1.0;
  m.data.assign(12, 0);
  m.data[5] = 100;
  m.data[11] = -1;
  return m;
}

TEST(FoxgloveAdapter, GridKeepsDimensionsAndCells) {
  foxglove::Grid g;
  ASSERT_TRUE(g.ParseFromString(gridMessage(smallMap())));
  EXPECT_EQ(g.column_count(), 4u);
  EXPECT_EQ(g.row_stride(), 4u);
  EXPECT_EQ(g.data().size() / g.row_stride(), 3u);
  EXPECT_DOUBLE_EQ(g.cell_size().x(), 0.5);
  EXPECT_DOUBLE_EQ(g.pose().position().x(), -1.0);
  ASSERT_EQ(g.fields_size(), 1);
  EXPECT_EQ(g.fields(0).type(), foxglove::PackedElementField::INT8);
  EXPECT_EQ(static_cast<std::int8_t>(g.data()[5]), 100);
  EXPECT_EQ(static_cast<std::int8_t>(g.data()[11]), -1);
}

TEST(FoxgloveAdapter, MapPatchesOutsideTheMapAreRefused) {
  auto map = smallMap();
  msgs::map_msgs::OccupancyGridUpdate u;
  u.x = 2;
  u.y = 1;
  u.width = 2;
  u.height = 2;
  u.data = {1, 2, 3, 4};
  ASSERT_TRUE(patchMap(map, u));
  EXPECT_EQ(map.data[1 * 4 + 2], 1);
  EXPECT_EQ(map.data[2 * 4 + 3], 4);
  u.x = 3;
  EXPECT_NE(patchMap(map, u).error().find("outside"), std::string::npos);
  u.x = -1;
  EXPECT_NE(patchMap(map, u).error().find("outside"), std::string::npos);
  u.x = 0;
  u.data.pop_back();
  EXPECT_NE(patchMap(map, u).error().find("does not match"), std::string::npos);
}

TEST(FoxgloveAdapter, TreesAreTwoLineListsWithinTheirBudget) {
  msgs::dtrrt_msgs::PlannerTrees t;
  for (int i = 0; i < 5; ++i) {
    msgs::dtrrt_msgs::WorkspaceNode w;
    w.x = float(i);
    w.parent = i - 1;
    t.workspace_nodes.push_back(w);
    msgs::dtrrt_msgs::StateNode s;
    s.x = float(i);
    s.parent = i - 1;
    t.state_nodes.push_back(s);
  }
  foxglove::SceneUpdate u;
  ASSERT_TRUE(u.ParseFromString(treesMessage(t, "map", 1000)));
  ASSERT_EQ(u.entities_size(), 2);
  EXPECT_EQ(u.entities(0).id(), "workspace_tree");
  EXPECT_EQ(u.entities(1).id(), "state_tree");
  EXPECT_EQ(u.entities(0).lines(0).type(), foxglove::LinePrimitive::LINE_LIST);
  EXPECT_EQ(u.entities(0).lines(0).points_size(), 8);  // four edges, two points each
  ASSERT_TRUE(u.ParseFromString(treesMessage(t, "map", 6)));
  EXPECT_LE(u.entities(0).lines(0).points_size() + u.entities(1).lines(0).points_size(), 6);
}

TEST(FoxgloveAdapter, ScanReadingsOutOfRangeAreInfinite) {
  msgs::sensor_msgs::LaserScan s;
  s.angle_min = -1.0f;
  s.angle_increment = 0.5f;
  s.range_min = 0.1f;
  s.range_max = 10.0f;
  s.ranges = {1.0f, 20.0f, std::numeric_limits<float>::quiet_NaN(), 0.05f, 2.0f};
  msgs::geometry_msgs::Transform mount;
  mount.translation.x = 0.1;
  foxglove::LaserScan m;
  ASSERT_TRUE(m.ParseFromString(laserScanMessage(s, "base_link", mount)));
  EXPECT_EQ(m.frame_id(), "base_link");
  EXPECT_DOUBLE_EQ(m.pose().position().x(), 0.1);
  EXPECT_DOUBLE_EQ(m.end_angle(), 1.0);
  ASSERT_EQ(m.ranges_size(), 5);
  EXPECT_DOUBLE_EQ(m.ranges(0), 1.0);
  for (int i : {1, 2, 3}) EXPECT_TRUE(std::isinf(m.ranges(i))) << i;
}

ClientPublish goal(const std::string& encoding, const std::string& schema, const std::string& payload) {
  return {ClientChannel{1, "/goal_pose", encoding, schema}, payload};
}

const std::optional<MapExtent> kMap = extentOf(smallMap());  // x in [-1, 1], y in [0, 1.5]

TEST(FoxgloveAdapter, JsonGoalBecomesPoseStamped) {
  auto g = goalFromClient(goal("json", "foxglove.PoseInFrame",
                               R"({"frame_id":"map","pose":{"position":{"x":0.5,"y":1.0,"z":0},
                                   "orientation":{"x":0,"y":0,"z":0.7071068,"w":0.7071068}}})"),
                          kMap);
  ASSERT_TRUE(g) << g.error();
  EXPECT_EQ(g->header.frame_id, "map");
  EXPECT_DOUBLE_EQ(g->pose.position.x, 0.5);
  EXPECT_NEAR(g->pose.orientation.z, std::sqrt(0.5), 1e-6);
  auto stamped = goalFromClient(goal("json", "geometry_msgs/msg/PoseStamped",
                                     R"({"header":{"frame_id":"map"},"pose":{"position":{"x":0,"y":0.2}}})"),
                                kMap);
  ASSERT_TRUE(stamped) << stamped.error();
  EXPECT_DOUBLE_EQ(stamped->pose.orientation.w, 1.0);
}

TEST(FoxgloveAdapter, BadGoalsAreRefusedWithTheFieldNamed) {
  auto err = [](const ClientPublish& m) { return goalFromClient(m, kMap).error(); };
  foxglove::PoseInFrame nan;
  nan.mutable_pose()->mutable_position()->set_x(std::numeric_limits<double>::quiet_NaN());
  nan.mutable_pose()->mutable_orientation()->set_w(1);
  EXPECT_NE(err(goal("protobuf", "foxglove.PoseInFrame", nan.SerializeAsString())).find("not finite"),
            std::string::npos);
  EXPECT_NE(err(goal("json", "foxglove.PoseInFrame", R"({"pose":{"position":{"x":1e6,"y":0}}})"))
                .find("outside the map"),
            std::string::npos);
  EXPECT_NE(err(goal("json", "foxglove.PoseInFrame", R"({"pose":{"position":{"x":"NaN","y":0}}})"))
                .find("pose.position.x"),
            std::string::npos);
  EXPECT_NE(err(goal("json", "foxglove.PoseInFrame", R"({"pose":{"position":{"y":0}}})")).find("missing"),
            std::string::npos);
  EXPECT_NE(err(goal("json", "foxglove.PoseInFrame",
                     R"({"pose":{"position":{"x":0,"y":0},"orientation":{"x":0,"y":0,"z":0,"w":0}}})"))
                .find("orientation"),
            std::string::npos);
  EXPECT_NE(
      err(goal("json", "foxglove.PoseInFrame", R"({"frame_id":"odom","pose":{"position":{"x":0,"y":0}}})"))
          .find("frame_id 'odom'"),
      std::string::npos);
  EXPECT_NE(err(goal("json", "foxglove.PoseInFrame", "{not json")).find("not a JSON object"),
            std::string::npos);
  EXPECT_NE(err(goal("protobuf", "foxglove.PoseInFrame", "\xff\xff\xff")).find("protobuf"),
            std::string::npos);
  EXPECT_NE(err(goal("json", "my.Goal", "{}")).find("schema 'my.Goal'"), std::string::npos);
}

}  // namespace
}  // namespace dtrrt::bridge
