#pragma once
// The planner node's one conversion point between wire types and core types. Everything received is
// validated here; a message that does not hold usable values comes back as an error naming the field.
#include <string>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/planner.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/frame_msgs.hpp"
#include "dtrrt/runtime/grid_msgs.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/messages.hpp"
#include "executive.hpp"

namespace dtrrt::planner {

using runtime::isFinite;
using runtime::toSeconds;
using runtime::toStamp;

using runtime::checkUpdate;
using runtime::gridFromMsg;
/// A goal in another frame than `frame` (an empty frame is taken as `frame`), with a NaN, or with an
/// orientation that is not a unit quaternion, is refused with the reason.
Expected<core::Goal> goalFromMsg(const msgs::geometry_msgs::PoseStamped& msg, double radius,
                                 const std::string& frame);
Expected<RobotFeedback> feedbackFromMsg(const msgs::nav_msgs::Odometry& msg);
Expected<runtime::StampedPose> poseFromMsg(const msgs::geometry_msgs::PoseWithCovarianceStamped& msg);

/// Absolute-time trajectory -> message stamped with its time of publication `sentAt` (the planner's clock),
/// points relative to it (the committed past has t < 0). The robot compares the stamp with its own clock to
/// find a skew, so it must be the sending time, not the first point's.
msgs::dtrrt_msgs::Trajectory trajectoryToMsg(const core::Trajectory& traj, std::uint64_t id,
                                             std::uint64_t planId, const std::string& frame, double sentAt);
msgs::nav_msgs::Path pathToMsg(const core::Trajectory& traj, const std::string& frame);
/// Edge polylines are decimated to at most about maxEdgePoints points in all.
msgs::dtrrt_msgs::PlannerTrees treesToMsg(const core::TreeView& view, std::uint64_t planId,
                                          const std::string& frame, double stamp, std::size_t maxEdgePoints);
/// What the status reports beyond the executive's own view.
struct StatusExtras {
  msgs::builtin_interfaces::Time goalStamp;         // of the goal in force
  msgs::builtin_interfaces::Time refusedGoalStamp;  // of the last goal refused
  std::uint64_t refusedInputs = 0;
  std::string lastRefusal;
  std::vector<msgs::dtrrt_msgs::RefusalCount> refusals;
  double cpuPercent = 0.0;
  double growthBudgetS = 0.0;
};
msgs::dtrrt_msgs::PlannerStatus statusToMsg(const ExecutiveStatus& status, double stamp,
                                            const StatusExtras& extras);

}  // namespace dtrrt::planner
