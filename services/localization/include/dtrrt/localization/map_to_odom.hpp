// map -> odom, the transform a localizer publishes on tf: the estimated pose in the map composed with the
// inverse of the odometry pose at the same time, so that map -> odom -> base_link is the estimate. The frame
// algebra is the core's (dtrrt/core/frames.hpp), shared with the onboard controller.
#pragma once

#include "dtrrt/core/frames.hpp"

namespace dtrrt::localization {

using Pose2 = core::Pose2;
using core::mapToOdom;
using OdomHistory = core::PoseHistory;

}  // namespace dtrrt::localization
