#pragma once

// Every parameter of the bridge, with its default, in one struct.
#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/param_binder.hpp"

namespace dtrrt::bridge {

struct BridgeParams {
  std::string bind = "127.0.0.1";  // loopback unless the user opts in to another address
  int port = 8765;                 // Foxglove's default; 0 picks a free port
  int client_buffer_kib = 8192;    // per client: frames beyond this are dropped for that client
  int max_client_frame_kib = 64;   // a client's binary frame larger than this is refused
  double map_rate_hz = 2.0;        // the map is re-sent whole after updates, at most this often
  double trees_rate_hz = 2.0;
  int trees_max_points = 400000;  // line points per trees message at most
  std::string pose_topic = "pose";
  std::string robot_frame_id = "base_link";
  std::string frame_id = "map";
  std::string log_level = "info";
};

void bindParams(runtime::ParamBinder& binder, BridgeParams& p);
Expected<void> validate(const BridgeParams& p);

}  // namespace dtrrt::bridge
