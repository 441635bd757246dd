// Multi-process: the mapping node publishes a map that a late subscriber receives; scans showing a new
// obstacle produce an update covering it; scans through a static wall never clear it; bad input is survived.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "dtrrt/proc/child_process.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/transport.hpp"

namespace dtrrt::mapping {
namespace {

using namespace std::chrono_literals;
namespace tp = dtrrt::transport;
using Grid = msgs::nav_msgs::OccupancyGrid;
using Update = msgs::map_msgs::OccupancyGridUpdate;

constexpr int kDomain = 64;  // this file's DDS domain (node tests use 60-79)
constexpr int kWidth = 80;   // 8 m x 4 m at 0.1 m
constexpr int kHeight = 40;
constexpr int kWallColumn = 50;  // static wall at x = 5.0 .. 5.1 m, rows 5..34
constexpr double kObstacleX = 3.0, kObstacleY = 2.05, kObstacleR = 0.25;  // a disc the map lacks
constexpr double kRobotX = 1.05, kRobotY = 2.05;

bool isWall(int cx, int cy) {
  return cx == kWallColumn && cy >= 5 && cy < 35;
}

void writeMap(const std::filesystem::path& dir) {
  std::ofstream pgm(dir / "room.pgm", std::ios::binary);
  pgm << "P5\n" << kWidth << " " << kHeight << "\n255\n";
  for (int row = 0; row < kHeight; ++row) {
    const int cy = kHeight - 1 - row;  // PGM row 0 is the top
    for (int cx = 0; cx < kWidth; ++cx) pgm.put(static_cast<char>(isWall(cx, cy) ? 0 : 254));
  }
  std::ofstream yaml(dir / "room.yaml");
  yaml << "image: room.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
       << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

// The test's world: the disc, and behind the wall's column a far wall at x = 7.5 (the world lacks the map's
// wall, so beams cross it). Beams that reach neither return nothing.
float rangeAt(double angle) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  const double ox = kRobotX - kObstacleX, oy = kRobotY - kObstacleY;
  const double b = ox * dx + oy * dy, c = ox * ox + oy * oy - kObstacleR * kObstacleR;
  if (b * b - c >= 0.0 && -b - std::sqrt(b * b - c) > 0.0)
    return static_cast<float>(-b - std::sqrt(b * b - c));
  if (dx > 0.2) return static_cast<float>((7.5 - kRobotX) / dx);
  return std::numeric_limits<float>::infinity();
}

msgs::sensor_msgs::LaserScan scan() {
  msgs::sensor_msgs::LaserScan s;
  s.header.frame_id = "laser";
  s.angle_min = static_cast<float>(-M_PI / 2);
  s.angle_increment = static_cast<float>(M_PI / 180);
  s.angle_max = s.angle_min + 180 * s.angle_increment;
  s.range_min = 0.05F;
  s.range_max = 10.0F;
  for (int i = 0; i <= 180; ++i) s.ranges.push_back(rangeAt(s.angle_min + i * s.angle_increment));
  return s;
}

// The base's odometry starts at its own origin: odom is map shifted by kOdomX, kOdomY (tf map -> odom).
constexpr double kOdomX = 1.5, kOdomY = -0.5;

/// Odometry of a robot at (x, y) in the map, in the odom frame.
msgs::nav_msgs::Odometry odom(double x, double y) {
  msgs::nav_msgs::Odometry o;
  o.header.frame_id = "odom";
  o.pose.pose.position.x = x - kOdomX;
  o.pose.pose.position.y = y - kOdomY;
  o.pose.pose.orientation = runtime::quaternionFromYaw(0.0);
  return o;
}

msgs::tf2_msgs::TFMessage mapToOdom() {
  msgs::tf2_msgs::TFMessage m;
  msgs::geometry_msgs::TransformStamped t;
  t.header.frame_id = "map";
  t.child_frame_id = "odom";
  t.transform.translation.x = kOdomX;
  t.transform.translation.y = kOdomY;
  t.transform.rotation = runtime::quaternionFromYaw(0.0);
  m.transforms.push_back(t);
  return m;
}

template <typename T>
class Inbox {
 public:
  void add(const T& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.push_back(m);
  }
  std::vector<T> items() {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_;
  }
  bool waitFor(std::size_t n, std::chrono::milliseconds timeout) {
    const auto give_up = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < give_up) {
      if (items().size() >= n) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

 private:
  std::mutex mutex_;
  std::vector<T> items_;
};

bool covers(const Update& u, int cx, int cy) {
  return cx >= u.x && cy >= u.y && cx < u.x + static_cast<int>(u.width) &&
         cy < u.y + static_cast<int>(u.height);
}

void apply(Grid& grid, const Update& u) {
  ASSERT_EQ(u.data.size(), static_cast<std::size_t>(u.width) * u.height);
  for (std::uint32_t r = 0; r < u.height; ++r) {
    for (std::uint32_t c = 0; c < u.width; ++c) {
      const int cx = u.x + static_cast<int>(c), cy = u.y + static_cast<int>(r);
      ASSERT_TRUE(cx >= 0 && cy >= 0 && cx < kWidth && cy < kHeight) << "update outside the map";
      grid.data[static_cast<std::size_t>(cy) * kWidth + cx] = u.data[r * u.width + c];
    }
  }
}

class MappingNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("dtrrt_mapping_node_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    writeMap(dir_);
    tp::TransportOptions options;
    options.domain = kDomain;
    options.participant_name = "test_mapping_node";
    auto participant = tp::Participant::create(options);
    ASSERT_TRUE(participant) << participant.error();
    participant_ = std::move(participant.value());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<proc::ChildProcess> startMapping() {
    auto c = proc::ChildProcess::spawn({DTRRT_MAPPING_BIN, "--domain", std::to_string(kDomain), "--map",
                                        (dir_ / "room.yaml").string(), "--update-period-s", "0.1"});
    EXPECT_NE(c, nullptr);
    return c;
  }

  template <typename T>
  std::unique_ptr<tp::Publisher<T>> publisher(const char* topic) {
    auto pub = participant_->createPublisher<T>(topic, tp::QosProfile::kSensor);
    EXPECT_TRUE(pub) << pub.error();
    return pub ? std::move(pub.value()) : nullptr;
  }
  template <typename T>
  std::unique_ptr<tp::Subscriber<T>> subscriber(const char* topic, tp::QosSettings qos, Inbox<T>& inbox) {
    auto sub = participant_->createSubscriber<T>(topic, qos, [&inbox](const T& m) { inbox.add(m); });
    EXPECT_TRUE(sub) << sub.error();
    return sub ? std::move(sub.value()) : nullptr;
  }

  std::filesystem::path dir_;
  std::unique_ptr<tp::Participant> participant_;
};

TEST_F(MappingNodeTest, LateSubscriberGetsMapAndNewObstacleArrivesAsUpdateWithoutClearingTheWall) {
  auto node = startMapping();
  ASSERT_TRUE(node->waitForLine("ready", 15s)) << node->output();
  std::this_thread::sleep_for(500ms);  // the map was published before anyone listened

  Inbox<Grid> maps;
  auto map_sub = subscriber<Grid>("map", tp::qos(tp::QosProfile::kMap), maps);
  ASSERT_TRUE(maps.waitFor(1, 10s)) << "late subscriber never got the map\n" << node->output();
  Grid grid = maps.items().front();
  ASSERT_EQ(grid.info.width, static_cast<std::uint32_t>(kWidth));
  ASSERT_EQ(grid.info.height, static_cast<std::uint32_t>(kHeight));
  EXPECT_NEAR(grid.info.resolution, 0.1, 1e-6);
  ASSERT_EQ(grid.data.size(), static_cast<std::size_t>(kWidth * kHeight));
  for (int cy = 5; cy < 35; ++cy) ASSERT_EQ(grid.data[cy * kWidth + kWallColumn], 100) << "wall row " << cy;
  const int obstacle_cx = static_cast<int>((kObstacleX - kObstacleR) / 0.1);  // the disc's near side
  const int obstacle_cy = static_cast<int>(kObstacleY / 0.1);
  ASSERT_EQ(grid.data[obstacle_cy * kWidth + obstacle_cx], 0) << "the obstacle must be new to the map";

  Inbox<Update> updates;
  auto updates_sub = subscriber<Update>("map_updates", tp::qos(tp::QosProfile::kCommand), updates);
  auto odom_pub = publisher<msgs::nav_msgs::Odometry>("odom");
  auto scan_pub = publisher<msgs::sensor_msgs::LaserScan>("scan");
  auto tf_pub = publisher<msgs::tf2_msgs::TFMessage>("tf");
  ASSERT_TRUE(odom_pub && scan_pub && tf_pub);
  const auto give_up = std::chrono::steady_clock::now() + 10s;
  while ((scan_pub->matchedCount() < 1 || odom_pub->matchedCount() < 1 || updates_sub->matchedCount() < 1) &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);

  // Garbage first: the node must survive it and keep working.
  msgs::sensor_msgs::LaserScan bad = scan();
  bad.angle_increment = 0.0F;
  msgs::sensor_msgs::LaserScan short_scan = scan();
  short_scan.ranges.resize(10);
  ASSERT_TRUE(scan_pub->publish(bad));  // no pose yet, then malformed
  ASSERT_TRUE(odom_pub->publish(odom(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  ASSERT_TRUE(odom_pub->publish(odom(-50.0, 1.0)));  // outside the map (with map -> odom, once it comes)
  ASSERT_TRUE(scan_pub->publish(scan()));
  ASSERT_TRUE(scan_pub->publish(short_scan));

  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(tf_pub->publish(mapToOdom()));
    ASSERT_TRUE(odom_pub->publish(odom(kRobotX, kRobotY)));
    ASSERT_TRUE(scan_pub->publish(i % 5 == 4 ? bad : scan()));
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE(updates.waitFor(1, 5s)) << node->output();
  std::this_thread::sleep_for(500ms);  // the last batch
  ASSERT_TRUE(node->running()) << node->output();

  bool covered = false;
  for (const Update& u : updates.items()) {
    covered = covered || covers(u, obstacle_cx, obstacle_cy);
    apply(grid, u);
  }
  EXPECT_TRUE(covered) << "no update covers the new obstacle's cell";
  EXPECT_EQ(grid.data[obstacle_cy * kWidth + obstacle_cx], 100) << "new obstacle not marked";
  for (int cy = 5; cy < 35; ++cy)
    EXPECT_EQ(grid.data[cy * kWidth + kWallColumn], 100) << "wall cleared at " << cy;
  EXPECT_EQ(grid.data[obstacle_cy * kWidth + 20], 0) << "free space in front of the robot marked";

  // A subscriber that (re)starts now still learns about the obstacle: the updates are transient-local.
  Inbox<Update> late_updates;
  auto late_sub = subscriber<Update>("map_updates", tp::qos(tp::QosProfile::kMap), late_updates);
  ASSERT_TRUE(late_updates.waitFor(updates.items().size(), 10s)) << node->output();
  bool late_covered = false;
  for (const Update& u : late_updates.items())
    late_covered = late_covered || covers(u, obstacle_cx, obstacle_cy);
  EXPECT_TRUE(late_covered);

  EXPECT_EQ(node->stop(), 0) << node->output();
  EXPECT_NE(node->output().find("scan ignored"), std::string::npos) << "bad input went unreported";
}

TEST_F(MappingNodeTest, MissingOrBrokenMapExitsWithAClearMessage) {
  auto missing = proc::ChildProcess::spawn(
      {DTRRT_MAPPING_BIN, "--domain", std::to_string(kDomain), "--map", (dir_ / "nope.yaml").string()});
  EXPECT_EQ(missing->waitExit(20s).value_or(-1), 2);
  EXPECT_NE(missing->output().find("nope.yaml"), std::string::npos) << missing->output();

  std::ofstream(dir_ / "broken.yaml") << "image: room.pgm\nresolution: -1\n";
  auto broken = proc::ChildProcess::spawn(
      {DTRRT_MAPPING_BIN, "--domain", std::to_string(kDomain), "--map", (dir_ / "broken.yaml").string()});
  EXPECT_EQ(broken->waitExit(20s).value_or(-1), 2);
  EXPECT_NE(broken->output().find("cannot load map"), std::string::npos) << broken->output();

  auto no_map = proc::ChildProcess::spawn({DTRRT_MAPPING_BIN, "--domain", std::to_string(kDomain)});
  EXPECT_EQ(no_map->waitExit(20s).value_or(-1), 2);
  EXPECT_NE(no_map->output().find("map is required"), std::string::npos) << no_map->output();
}

}  // namespace
}  // namespace dtrrt::mapping
