#include "dtrrt/runtime/grid_msgs.hpp"

#include <cmath>

#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::runtime {
Expected<core::OccupancyGrid> gridFromMsg(const msgs::nav_msgs::OccupancyGrid& msg) {
  using R = Expected<core::OccupancyGrid>;
  const auto& info = msg.info;
  if (!(std::isfinite(info.resolution) && info.resolution > 0.0f))
    return R::failure("map resolution must be > 0");
  if (info.width == 0 || info.height == 0) return R::failure("map has no cells");
  if (static_cast<std::uint64_t>(info.width) * info.height != msg.data.size()) {
    return R::failure("map data holds " + std::to_string(msg.data.size()) + " cells, width*height is " +
                      std::to_string(static_cast<std::uint64_t>(info.width) * info.height));
  }
  if (!isFinite(info.origin)) return R::failure("map origin is not finite");
  const double yaw = yawOf(info.origin.orientation);
  if (!std::isfinite(yaw) || std::abs(yaw) > 1e-6) return R::failure("rotated map origins are not supported");
  core::OccupancyGrid g;
  g.width = static_cast<int>(info.width);
  g.height = static_cast<int>(info.height);
  g.resolution = info.resolution;
  g.origin = {info.origin.position.x, info.origin.position.y, 0.0};
  g.cells = msg.data;
  return g;
}

Expected<void> checkUpdate(const msgs::map_msgs::OccupancyGridUpdate& msg) {
  if (static_cast<std::uint64_t>(msg.width) * msg.height != msg.data.size()) {
    return Error{"map update data holds " + std::to_string(msg.data.size()) + " cells, width*height is " +
                 std::to_string(static_cast<std::uint64_t>(msg.width) * msg.height)};
  }
  return {};
}

Expected<void> applyUpdate(core::OccupancyGrid& grid, const msgs::map_msgs::OccupancyGridUpdate& msg) {
  if (auto err = checkUpdate(msg); !err) return err;
  return grid.applyPatch(msg.x, msg.y, static_cast<int>(msg.width), static_cast<int>(msg.height), msg.data);
}

}  // namespace dtrrt::runtime
