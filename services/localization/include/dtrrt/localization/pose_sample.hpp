// The pose estimate as a plain value: what the localization node publishes, logs and replays.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace dtrrt::localization {

struct PoseSample {
  std::int64_t stamp_ns = 0;         // the time the pose refers to
  std::int64_t receive_time_ns = 0;  // when it was published (steady clock of the writer)
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  std::array<double, 36> covariance{};  // 6x6 row-major over (x, y, z, roll, pitch, yaw)
  std::string frame_id = "map";

  bool operator==(const PoseSample&) const = default;
};

// True when every number is finite: a sample that is not must never reach the wire.
bool isFinite(const PoseSample& sample);

}  // namespace dtrrt::localization
