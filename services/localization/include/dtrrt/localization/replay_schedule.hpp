// When each logged sample is republished during replay.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"
#include "dtrrt/localization/pose_sample.hpp"

namespace dtrrt::localization {

inline constexpr double kMaxReplayRate = 1000.0;

// Returns an empty string for a usable --rate (finite, > 0, <= kMaxReplayRate), else why not.
Expected<void> validateRate(double rate);

// Offset of each sample's publication from the first one's: the logged receive-time intervals divided by
// rate. A receive time that goes backwards (the reader rejects such logs, but a caller may build samples
// itself) is treated as no gap, so the schedule is always non-decreasing.
std::vector<std::int64_t> replayOffsets(const std::vector<PoseSample>& samples, double rate);

}  // namespace dtrrt::localization
