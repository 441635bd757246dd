// The one place where the localization process converts between wire messages and its value types.
#pragma once

#include <cstdint>

#include "dtrrt/localization/pose_estimator.hpp"
#include "dtrrt/localization/pose_sample.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::localization {

// The pose of a ground-truth odometry message; a bad quaternion gives a NaN theta, which the estimator drops.
TruthSample toTruth(const msgs::nav_msgs::Odometry& msg);

// stamp_shift_ns is added to the sample's stamp (replay restamping; 0 otherwise).
msgs::geometry_msgs::PoseWithCovarianceStamped toPoseMessage(const PoseSample& sample,
                                                             std::int64_t stamp_shift_ns = 0);

// The inverse, used by tests that record what they receive.
PoseSample fromPoseMessage(const msgs::geometry_msgs::PoseWithCovarianceStamped& msg,
                           std::int64_t receive_ns);

}  // namespace dtrrt::localization
