// libFuzzer target: the localization log reader (localization::parsePoseLog, what readPoseLog does with a
// file's bytes: length-delimited Protobuf, a header record then samples), on the input as a whole log.
#include "dtrrt/localization/pose_log.hpp"

#include <cmath>
#include <cstdint>
#include <string_view>

#include "quiet_protobuf.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dtrrt::fuzz::quietProtobuf();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using dtrrt::localization::LogStatus;
  const auto log =
      dtrrt::localization::parsePoseLog(std::string_view(reinterpret_cast<const char*>(data), size));
  // What replay relies on: an error whenever the status is not ok, the dropped tail within the file (none
  // when ok), and only finite samples.
  const bool ok = log.status == LogStatus::kOk;
  if (ok != log.error.empty() || log.file_bytes != size || log.dropped_bytes > size ||
      (ok && log.dropped_bytes != 0))
    __builtin_trap();
  for (const auto& s : log.samples) {
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta)) __builtin_trap();
  }
  return 0;
}
