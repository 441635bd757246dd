#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ascii_grid.hpp"
#include "dtrrt/mapping/obstacle_layer.hpp"

namespace dtrrt::mapping {
namespace {

using testing::parseAscii;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// 20 x 7 cells of 1 m, a static wall at column 12 (rows 1..5) and a band of unknown cells at column 16.
const std::vector<std::string> kRoom = {
    "....................",  //
    "............#...?...",  //
    "............#...?...",  //
    "............#...?...",  //
    "............#...?...",  //
    "............#...?...",  //
    "....................",  //
};

// One beam straight along +x.
Scan beamAlongX(float range) {
  Scan s;
  s.angle_min = 0.0F;
  s.angle_max = 0.0F;
  s.angle_increment = 0.01F;
  s.range_min = 0.1F;
  s.range_max = 30.0F;
  s.ranges = {range};
  return s;
}

// The room's cells are 1 m, so its beams are longer than the 4 m a real layer marks out to.
LayerParams roomParams() {
  LayerParams p;
  p.max_mark_range = 30.0;
  return p;
}

ObstacleLayer room(LayerParams p = roomParams()) {
  return ObstacleLayer(parseAscii(kRoom), p);
}

const core::Pose2 kRobot{1.5, 3.5, 0.0};  // cell (1, 3), looking at the wall along row 3

TEST(ObstacleLayer, NewObstacleIsMarkedOnlyAfterHitsToMarkScans) {
  ObstacleLayer layer = room();
  const Scan scan = beamAlongX(6.0F);  // ends in cell (7, 3), free in the static map
  for (int i = 1; i < 3; ++i) {
    EXPECT_EQ(layer.addScan(scan, kRobot).status, ScanStatus::kOk);
    EXPECT_EQ(layer.value(7, 3), kFree) << "marked after " << i << " scans";
  }
  const ScanResult r = layer.addScan(scan, kRobot);
  EXPECT_EQ(r.cells_changed, 1);
  EXPECT_EQ(layer.value(7, 3), kOccupied);
}

TEST(ObstacleLayer, ChangedRegionCoversTheNewObstacleWithCurrentValues) {
  ObstacleLayer layer = room();
  for (int i = 0; i < 3; ++i) layer.addScan(beamAlongX(6.0F), kRobot);
  ASSERT_TRUE(layer.hasChanges());
  const auto patches = layer.takeChangedRegions();
  ASSERT_EQ(patches.size(), 1U);
  EXPECT_EQ(patches[0].box, (CellBox{7, 3, 1, 1}));
  ASSERT_EQ(patches[0].data.size(), 1U);
  EXPECT_EQ(patches[0].data[0], kOccupied);
  EXPECT_FALSE(layer.hasChanges());
  EXPECT_TRUE(layer.takeChangedRegions().empty());
}

TEST(ObstacleLayer, ScanThroughStaticWallNeverClearsIt) {
  ObstacleLayer layer = room();
  // Beams that pass through the wall and end far behind it, or return nothing at all.
  for (int i = 0; i < 20; ++i) {
    layer.addScan(beamAlongX(15.0F), kRobot);
    layer.addScan(beamAlongX(kInf), kRobot);
  }
  for (int cy = 1; cy <= 5; ++cy) {
    EXPECT_EQ(layer.value(12, cy), kOccupied) << "wall cell (12, " << cy << ")";
    EXPECT_TRUE(layer.isStaticObstacle(12, cy));
  }
}

TEST(ObstacleLayer, ReturnsFromAWallFaceDoNotMarkTheCellInFrontOfIt) {
  ObstacleLayer layer = room();
  // The wall's face is at x = 12; ranges a hair short of it (rounding in a simulator's ray cast) still belong
  // to the wall, not to the free cell (11, 3).
  for (int i = 0; i < 10; ++i) layer.addScan(beamAlongX(10.5F - 1e-5F), kRobot);
  EXPECT_EQ(layer.value(11, 3), kFree);
  EXPECT_FALSE(layer.hasChanges());
}

TEST(ObstacleLayer, MarkedObstacleClearsWhenRaysPassThroughIt) {
  ObstacleLayer layer = room();
  for (int i = 0; i < 3; ++i) layer.addScan(beamAlongX(6.0F), kRobot);
  ASSERT_EQ(layer.value(7, 3), kOccupied);
  layer.takeChangedRegions();
  int scans = 0;
  while (layer.value(7, 3) == kOccupied && scans < 10) {
    layer.addScan(beamAlongX(10.0F), kRobot);  // the obstacle has moved away: the beam now passes the cell
    ++scans;
  }
  EXPECT_EQ(layer.value(7, 3), kFree);
  EXPECT_LE(scans, LayerParams{}.max_evidence);
  const auto patches = layer.takeChangedRegions();
  ASSERT_FALSE(patches.empty());
}

TEST(ObstacleLayer, InconsistentNoiseHitsNeverMark) {
  ObstacleLayer layer = room();
  // A spurious short return every other scan, with the beam passing that cell in between.
  for (int i = 0; i < 20; ++i) {
    layer.addScan(beamAlongX(i % 2 == 0 ? 4.0F : 9.0F), kRobot);
    EXPECT_EQ(layer.value(5, 3), kFree);
  }
}

TEST(ObstacleLayer, RaysNeverTurnUnknownStaticCellsIntoFree) {
  ObstacleLayer layer = room();
  // Row 6 has no wall: beams reach the unknown column 16 only above it.
  const core::Pose2 above_wall{1.5, 6.5, 0.0};
  core::Pose2 behind{13.5, 3.5, 0.0};
  for (int i = 0; i < 5; ++i) layer.addScan(beamAlongX(kInf), behind);
  EXPECT_EQ(layer.value(16, 3), kUnknown);
  for (int i = 0; i < 5; ++i) layer.addScan(beamAlongX(18.0F), above_wall);
  EXPECT_EQ(layer.value(16, 6), kFree);  // row 6 is free in the static map and stays free
}

TEST(ObstacleLayer, NaNAndTooShortBeamsAreSkipped) {
  ObstacleLayer layer = room();
  Scan scan = beamAlongX(kNaN);
  scan.angle_max = 0.03F;
  scan.ranges = {kNaN, -kInf, 0.05F, 6.0F};
  const ScanResult r = layer.addScan(scan, kRobot);
  EXPECT_EQ(r.status, ScanStatus::kOk);
  EXPECT_EQ(r.beams_skipped, 3);
  EXPECT_EQ(r.beams_used, 1);
}

TEST(ObstacleLayer, ReturnsBeyondTheMarkRangeClearButNeverMark) {
  LayerParams short_reach = roomParams();
  short_reach.max_mark_range = 5.0;  // a 6 m return is too far to mark, near enough to clear
  ObstacleLayer near_only = room(short_reach);
  for (int i = 0; i < 5; ++i) near_only.addScan(beamAlongX(6.0F), kRobot);
  EXPECT_EQ(near_only.value(7, 3), kFree);
  EXPECT_FALSE(near_only.hasChanges());
  for (int i = 0; i < 3; ++i) near_only.addScan(beamAlongX(3.0F), kRobot);
  EXPECT_EQ(near_only.value(4, 3), kOccupied) << "a 3 m return is within the mark range";
}

TEST(ObstacleLayer, BeyondRangeMaxIsNoReturn) {
  ObstacleLayer layer = room();
  Scan scan = beamAlongX(6.0F);
  scan.range_max = 5.0F;  // the 6 m reading is out of range: no hit
  for (int i = 0; i < 5; ++i) layer.addScan(scan, kRobot);
  EXPECT_EQ(layer.value(7, 3), kFree);
  EXPECT_FALSE(layer.hasChanges());
}

// Found by fuzz/dds_cyclonedds (a sensor_msgs/LaserScan): a finite but huge range_max is a valid limit, and
// beams out to it took cell coordinates past INT_MAX (undefined behaviour). Beams are cut at the map's edge.
TEST(ObstacleLayer, HugeRangesAreCutAtTheMapsEdge) {
  ObstacleLayer layer = room();
  for (int i = 0; i < 3; ++i) layer.addScan(beamAlongX(6.0F), kRobot);
  ASSERT_EQ(layer.value(7, 3), kOccupied);
  Scan far = beamAlongX(1e19F);  // a return far beyond the map: the beam passes (7, 3)
  far.range_max = 1e20F;
  Scan none = far;
  none.ranges = {kInf};  // no return: clears out to range_max
  for (int i = 0; i < LayerParams{}.max_evidence; ++i) {
    EXPECT_EQ(layer.addScan(i % 2 == 0 ? far : none, kRobot).status, ScanStatus::kOk);
  }
  EXPECT_EQ(layer.value(7, 3), kFree);
  EXPECT_EQ(layer.value(12, 3), kOccupied);  // the static wall stays
}

struct BadScanCase {
  const char* name;
  Scan scan;
  core::Pose2 pose;
  ScanStatus expected;
};

std::vector<BadScanCase> badScans() {
  std::vector<BadScanCase> cases;
  Scan ok = beamAlongX(6.0F);
  Scan s = ok;
  s.ranges.clear();
  cases.push_back({"empty", s, kRobot, ScanStatus::kEmptyScan});
  s = ok;
  s.angle_increment = 0.0F;
  cases.push_back({"zero increment", s, kRobot, ScanStatus::kBadAngles});
  s = ok;
  s.angle_min = kNaN;
  cases.push_back({"nan angle", s, kRobot, ScanStatus::kBadAngles});
  s = ok;
  s.angle_max = 1.0F;  // 101 beams promised, 1 given
  cases.push_back({"count mismatch", s, kRobot, ScanStatus::kBeamCountMismatch});
  s = ok;
  s.range_max = kInf;
  cases.push_back({"inf range_max", s, kRobot, ScanStatus::kBadRangeLimits});
  s = ok;
  s.range_min = 40.0F;
  cases.push_back({"reversed limits", s, kRobot, ScanStatus::kBadRangeLimits});
  s = ok;
  s.ranges.assign(20000, 1.0F);
  s.angle_max = 19999 * s.angle_increment;
  cases.push_back({"too many beams", s, kRobot, ScanStatus::kTooManyBeams});
  cases.push_back({"nan pose", ok, core::Pose2{kNaN, 1.0, 0.0}, ScanStatus::kPoseNotFinite});
  cases.push_back({"pose outside", ok, core::Pose2{-0.5, 3.0, 0.0}, ScanStatus::kPoseOutsideMap});
  cases.push_back({"pose far outside", ok, core::Pose2{1e9, 3.0, 0.0}, ScanStatus::kPoseOutsideMap});
  return cases;
}

TEST(ObstacleLayer, MalformedScansAreRejectedAndChangeNothing) {
  for (const auto& c : badScans()) {
    ObstacleLayer layer = room(LayerParams{.hits_to_mark = 1});
    const auto before = layer.merged();
    const ScanResult r = layer.addScan(c.scan, c.pose);
    EXPECT_EQ(r.status, c.expected) << c.name << ": got " << toString(r.status);
    EXPECT_EQ(layer.merged(), before) << c.name;
    EXPECT_FALSE(layer.hasChanges()) << c.name;
  }
}

TEST(ObstacleLayer, FullCircleScanMarksARingOfObstacles) {
  // A 360-beam scan from the middle of an open 40 x 40 map, every beam returning at 5 m.
  ObstacleLayer layer(parseAscii(std::vector<std::string>(40, std::string(40, '.')), 0.25),
                      LayerParams{.hits_to_mark = 1});
  Scan s;
  s.angle_min = -static_cast<float>(M_PI);
  s.angle_increment = static_cast<float>(2 * M_PI / 360);
  s.angle_max = s.angle_min + 359 * s.angle_increment;
  s.range_min = 0.1F;
  s.range_max = 8.0F;
  s.ranges.assign(360, 3.1F);
  const ScanResult r = layer.addScan(s, core::Pose2{5.0, 5.0, 0.3});
  EXPECT_EQ(r.status, ScanStatus::kOk);
  EXPECT_GT(r.cells_changed, 40);
  EXPECT_EQ(layer.value(20, 20), kFree);      // the robot's own cell
  EXPECT_EQ(layer.value(32, 20), kOccupied);  // 3.1 m east of the robot
  const auto patches = layer.takeChangedRegions();
  long covered = 0;
  for (const auto& p : patches) {
    EXPECT_EQ(p.data.size(), static_cast<std::size_t>(p.box.area()));
    for (const auto v : p.data) covered += v == kOccupied ? 1 : 0;
  }
  EXPECT_GE(covered, r.cells_changed);
}

core::OccupancyGrid gridOf(int width, int height, double resolution, std::size_t cells) {
  core::OccupancyGrid grid;
  grid.width = width;
  grid.height = height;
  grid.resolution = resolution;
  grid.cells.assign(cells, 0);
  return grid;
}

TEST(ObstacleLayer, BadGeometryIsAProgrammingError) {
  EXPECT_THROW(ObstacleLayer(gridOf(0, 5, 1.0, 0)), std::invalid_argument);
  EXPECT_THROW(ObstacleLayer(gridOf(2, 2, 1.0, 3)), std::invalid_argument);
  EXPECT_THROW(ObstacleLayer(gridOf(2, 2, 0.0, 4)), std::invalid_argument);
}

}  // namespace
}  // namespace dtrrt::mapping
