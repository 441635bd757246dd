#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <utility>
#include <vector>

#include "dtrrt/mapping/ray_trace.hpp"
#include "dtrrt/mapping/update_regions.hpp"

namespace dtrrt::mapping {
namespace {

// Geometry only: ray tracing never reads the cells.
core::OccupancyGrid grid10() {
  core::OccupancyGrid g;
  g.width = 10;
  g.height = 10;
  g.resolution = 1.0;
  return g;
}

std::vector<std::pair<int, int>> trace(const core::OccupancyGrid& g, CellPoint a, CellPoint b) {
  std::vector<std::pair<int, int>> cells;
  traceRay(g, a, b, [&](int x, int y) { cells.emplace_back(x, y); });
  return cells;
}

TEST(RayTrace, StraightRayVisitsEveryCellFromStartToEnd) {
  const auto cells = trace(grid10(), {0.5, 2.5}, {6.5, 2.5});
  ASSERT_EQ(cells.size(), 7U);
  for (int i = 0; i <= 6; ++i) EXPECT_EQ(cells[i], std::make_pair(i, 2));
}

TEST(RayTrace, DiagonalRayIsFourConnectedAndEndsInEndCell) {
  const auto cells = trace(grid10(), {0.2, 0.7}, {8.9, 5.3});
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(cells.front(), std::make_pair(0, 0));
  EXPECT_EQ(cells.back(), std::make_pair(8, 5));
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int step =
        std::abs(cells[i].first - cells[i - 1].first) + std::abs(cells[i].second - cells[i - 1].second);
    EXPECT_EQ(step, 1) << "gap at " << i;
  }
}

TEST(RayTrace, StopsAtTheGridBorder) {
  const auto cells = trace(grid10(), {5.5, 5.5}, {-20.0, 5.5});
  ASSERT_EQ(cells.size(), 6U);
  EXPECT_EQ(cells.back(), std::make_pair(0, 5));
}

TEST(RayTrace, ZeroLengthRayVisitsItsCell) {
  const auto cells = trace(grid10(), {3.3, 4.4}, {3.3, 4.4});
  ASSERT_EQ(cells.size(), 1U);
  EXPECT_EQ(cells[0], std::make_pair(3, 4));
}

TEST(RayTrace, WorldToCellHonoursOriginAndYaw) {
  core::OccupancyGrid g = grid10();
  g.resolution = 0.5;
  g.origin.x = 1.0;
  g.origin.y = -2.0;
  CellPoint c = worldToCell(g, 2.0, -1.0);
  EXPECT_NEAR(c.u, 2.0, 1e-12);
  EXPECT_NEAR(c.v, 2.0, 1e-12);
  g.origin.theta = M_PI / 2;  // map x axis points along world +y
  c = worldToCell(g, 1.0, 0.0);
  EXPECT_NEAR(c.u, 4.0, 1e-12);
  EXPECT_NEAR(c.v, 0.0, 1e-12);
}

std::vector<int> cellIndices(const std::vector<std::pair<int, int>>& xy, int width) {
  std::vector<int> out;
  for (const auto& [x, y] : xy) out.push_back(y * width + x);
  return out;
}

bool covered(const std::vector<CellBox>& boxes, int x, int y) {
  for (const auto& b : boxes) {
    if (x >= b.x && x < b.x + b.width && y >= b.y && y < b.y + b.height) return true;
  }
  return false;
}

TEST(UpdateRegions, DistantChangesGiveSeparateTightBoxes) {
  const std::vector<std::pair<int, int>> xy{{2, 3}, {3, 3}, {3, 4}, {90, 80}, {91, 81}};
  const auto boxes = groupChangedCells(cellIndices(xy, 100), 100, RegionParams{});
  ASSERT_EQ(boxes.size(), 2U);
  EXPECT_EQ(boxes[0], (CellBox{2, 3, 2, 2}));
  EXPECT_EQ(boxes[1], (CellBox{90, 80, 2, 2}));
}

TEST(UpdateRegions, NeighbouringTilesMergeIntoOneBox) {
  // Cells on both sides of a tile border: two tile boxes that merge at no cost.
  const std::vector<std::pair<int, int>> xy{{31, 5}, {32, 5}, {33, 5}};
  const auto boxes = groupChangedCells(cellIndices(xy, 100), 100, RegionParams{});
  ASSERT_EQ(boxes.size(), 1U);
  EXPECT_EQ(boxes[0], (CellBox{31, 5, 3, 1}));
}

TEST(UpdateRegions, MaxRegionsIsRespectedAndEveryCellCovered) {
  std::vector<std::pair<int, int>> xy;
  for (int i = 0; i < 10; ++i) xy.emplace_back(i * 40 + 3, (i % 3) * 50 + 7);
  RegionParams p;
  p.max_regions = 3;
  const auto boxes = groupChangedCells(cellIndices(xy, 400), 400, p);
  EXPECT_LE(boxes.size(), 3U);
  EXPECT_GE(boxes.size(), 1U);
  for (const auto& [x, y] : xy) EXPECT_TRUE(covered(boxes, x, y)) << x << "," << y;
}

TEST(UpdateRegions, EmptyInputGivesNoBoxes) {
  EXPECT_TRUE(groupChangedCells({}, 10, RegionParams{}).empty());
}

}  // namespace
}  // namespace dtrrt::mapping
