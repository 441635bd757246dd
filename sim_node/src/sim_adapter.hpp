#pragma once
// The simulator's one conversion point between wire types and core types.
#include "dtrrt/core/types.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::sim {

using runtime::toSeconds;
using runtime::toStamp;

msgs::nav_msgs::Odometry toOdometry(const core::State& s, double stamp, const std::string& frame,
                                    const std::string& childFrame);
/// One planar transform parent -> child (the child's pose in the parent frame), as tf carries it.
msgs::geometry_msgs::TransformStamped toTransform(const core::State& childPose, double stamp,
                                                  const std::string& parent, const std::string& child);

}  // namespace dtrrt::sim
