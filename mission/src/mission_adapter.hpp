#pragma once
// The mission client's one conversion point between wire types and core types.
#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/planner.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/grid_msgs.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::mission {

using runtime::applyUpdate;
using runtime::gridFromMsg;
using runtime::toSeconds;
using runtime::toStamp;
core::TreeView treesFromMsg(const msgs::dtrrt_msgs::PlannerTrees& msg);
core::Trajectory trajectoryFromMsg(const msgs::dtrrt_msgs::Trajectory& msg);
msgs::geometry_msgs::PoseStamped goalToMsg(double x, double y, double theta, const std::string& frame);
const char* statusName(std::uint8_t code);

}  // namespace dtrrt::mission
