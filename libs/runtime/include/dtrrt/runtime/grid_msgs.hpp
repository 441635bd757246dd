// The map messages <-> the core's grid, in one place for every node: a map message that does not describe a
// usable grid is refused with the field that is wrong.
#pragma once

#include <string>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::runtime {

/// Resolution > 0 and finite, width * height == data size, a finite, unrotated origin.
Expected<core::OccupancyGrid> gridFromMsg(const msgs::nav_msgs::OccupancyGrid& msg);
/// "" when width * height matches the data; else why not. (Bounds against a grid are the grid's to check.)
Expected<void> checkUpdate(const msgs::map_msgs::OccupancyGridUpdate& msg);
/// checkUpdate, then the patch; "" when applied.
Expected<void> applyUpdate(core::OccupancyGrid& grid, const msgs::map_msgs::OccupancyGridUpdate& msg);

}  // namespace dtrrt::runtime
