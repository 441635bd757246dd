#include "bridge_params.hpp"

namespace dtrrt::bridge {

void bindParams(runtime::ParamBinder& b, BridgeParams& p) {
  b.add("bind", p.bind, "Address to listen on (127.0.0.1: this computer only; 0.0.0.0: every interface)",
        "--bind");
  b.add("port", p.port, "TCP port of the WebSocket server and the viewer (0: any free port)", "--port");
  b.add("client_buffer_kib", p.client_buffer_kib,
        "Send buffer per client; a slow client loses frames beyond it (KiB)");
  b.add("max_client_frame_kib", p.max_client_frame_kib, "Largest binary frame a client may send (KiB)");
  b.add("map_rate_hz", p.map_rate_hz, "The map is re-sent after updates at most this often (Hz)");
  b.add("trees_rate_hz", p.trees_rate_hz, "The trees are sent at most this often (Hz)", "--trees-rate-hz");
  b.add("trees_max_points", p.trees_max_points, "Line points per trees message at most");
  b.add("pose_topic", p.pose_topic, "The robot's pose (PoseWithCovarianceStamped, localization)");
  b.add("robot_frame_id", p.robot_frame_id, "The robot's frame");
  b.add("frame_id", p.frame_id, "The map's frame");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
}

Expected<void> validate(const BridgeParams& p) {
  std::string out;
  auto need = [&out](bool ok, const std::string& what) {
    if (!ok) out += (out.empty() ? "" : "; ") + what;
  };
  need(!p.bind.empty(), "bind must name an address (127.0.0.1 for this computer only)");
  need(p.port >= 0 && p.port <= 65535, "port must be in [0, 65535]");
  need(p.client_buffer_kib >= 64 && p.client_buffer_kib <= (1 << 20),
       "client_buffer_kib must be in [64, 1048576]");
  need(p.max_client_frame_kib >= 1 && p.max_client_frame_kib <= 4096,
       "max_client_frame_kib must be in [1, 4096]");
  need(p.map_rate_hz > 0.0 && p.map_rate_hz <= 50.0, "map_rate_hz must be in (0, 50]");
  need(p.trees_rate_hz > 0.0 && p.trees_rate_hz <= 50.0, "trees_rate_hz must be in (0, 50]");
  need(p.trees_max_points >= 2, "trees_max_points must be >= 2");
  need(!p.pose_topic.empty(), "pose_topic must name a topic");
  return failIfAny(out);
}

}  // namespace dtrrt::bridge
