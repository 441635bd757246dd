// bridge: Foxglove and Lichtblick (foxglove.websocket.v1) and the built-in web viewer, over DDS.
#include "bridge_node.hpp"
#include "dtrrt/runtime/node_main.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<bridge::BridgeNode, bridge::BridgeParams>(
      argc, argv, "bridge", "a Foxglove WebSocket server and a web viewer for the node set; goals from either",
      [](runtime::ParamBinder& b, bridge::BridgeParams& p) { bridge::bindParams(b, p); },
      [](const bridge::BridgeParams& p) { return bridge::validate(p); });
}
