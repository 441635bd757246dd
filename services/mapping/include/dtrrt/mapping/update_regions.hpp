// Grouping changed cells into a few rectangles to publish as map_msgs/OccupancyGridUpdate.
//
// One bounding box of everything would resend most of the map when two distant cells change; one update per
// cell would flood the wire. So changed cells are binned into square tiles, each tile's changed cells give a
// tight box, and boxes are merged while merging costs little (the union adds at most `merge_slack_cells`
// cells beyond the two boxes) or while there are more than `max_regions`.
#pragma once

#include <span>
#include <vector>

#include "dtrrt/mapping/grid_types.hpp"

namespace dtrrt::mapping {

struct RegionParams {
  int tile_cells = 32;
  int max_regions = 8;
  long merge_slack_cells = 256;
};

CellBox unionBox(const CellBox& a, const CellBox& b);

// `cells` are indices (cy * grid_width + cx). Every changed cell lies in at least one returned box, and there
// are at most max_regions boxes (at least 1). Empty input gives no boxes.
std::vector<CellBox> groupChangedCells(std::span<const int> cells, int grid_width,
                                       const RegionParams& params);

}  // namespace dtrrt::mapping
