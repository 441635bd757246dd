#include "dtrrt/localization/replay_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dtrrt::localization {

Expected<void> validateRate(double rate) {
  if (std::isfinite(rate) && rate > 0.0 && rate <= kMaxReplayRate) {
    return {};
  }
  std::ostringstream os;
  os << "replay rate " << rate << " must be > 0 and <= " << kMaxReplayRate;
  return Error{os.str()};
}

std::vector<std::int64_t> replayOffsets(const std::vector<PoseSample>& samples, double rate) {
  std::vector<std::int64_t> offsets;
  offsets.reserve(samples.size());
  double elapsed = 0.0;  // in log nanoseconds, accumulated gap by gap so that a backwards step costs nothing
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0) {
      const auto gap = samples[i].receive_time_ns - samples[i - 1].receive_time_ns;
      elapsed += static_cast<double>(std::max<std::int64_t>(gap, 0));
    }
    offsets.push_back(static_cast<std::int64_t>(std::llround(elapsed / rate)));
  }
  return offsets;
}

}  // namespace dtrrt::localization
