// libFuzzer target: what a Foxglove client sends the bridge. The input is a sequence of frames, each a kind
// byte, a 16-bit little-endian length (cut to what is left) and the frame's bytes; an odd kind is a text
// frame (ClientSession::onText), an even one a binary frame (onBinary), and a binary frame that resolves to a
// channel the client advertised goes to goalFromClient, against a known map when bit 1 of the kind is set.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "foxglove_adapter.hpp"
#include "quiet_protobuf.hpp"
#include "ws_protocol.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dtrrt::fuzz::quietProtobuf();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtrrt::bridge::ClientSession session(1 << 16);
  const dtrrt::bridge::MapExtent map{"map", -1.0, -2.0, 16.0, 10.0};
  std::size_t at = 0;
  while (size - at >= 3) {
    const std::uint8_t kind = data[at];
    const std::size_t length = std::min<std::size_t>(data[at + 1] | (data[at + 2] << 8), size - at - 3);
    const std::string_view frame(reinterpret_cast<const char*>(data + at + 3), length);
    at += 3 + length;
    if (kind % 2 == 1) {
      (void)session.onText(frame);
      continue;
    }
    auto publish = session.onBinary(frame);
    if (!publish) continue;
    auto goal = dtrrt::bridge::goalFromClient(*publish, (kind & 2) != 0 ? std::optional(map) : std::nullopt);
    // A goal the bridge sends is one the planner takes: finite, in the map's frame, a unit quaternion.
    if (goal) {
      const auto& p = goal->pose;
      const auto& q = p.orientation;
      const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
      if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || goal->header.frame_id != "map" ||
          !(std::abs(norm - 1.0) < 1e-6)) {
        __builtin_trap();
      }
    }
  }
  return 0;
}
