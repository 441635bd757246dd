// bridge: Foxglove and Lichtblick (foxglove.websocket.v1) and the built-in web viewer, over DDS.
#include <malloc.h>

#include "bridge_node.hpp"
#include "dtrrt/runtime/node_main.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  // The bridge builds and copies megabyte frames (trees, maps) several times a second. With glibc's defaults
  // each lands in fresh pages from the kernel and faults them in again: 16 ms per 1.2 MB tree on this kind of
  // virtual machine, 1.2 ms with the memory kept. This keeps at most 128 MiB of freed heap for reuse.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  return runtime::runNodeMain<bridge::BridgeNode, bridge::BridgeParams>(
      argc, argv, "bridge",
      "a Foxglove WebSocket server and a web viewer for the node set; goals from either",
      [](runtime::ParamBinder& b, bridge::BridgeParams& p) { bridge::bindParams(b, p); },
      [](const bridge::BridgeParams& p) { return bridge::validate(p); });
}
