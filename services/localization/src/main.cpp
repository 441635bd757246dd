// localization: a pose estimate from the simulator's ground truth (live), recorded or replayed from a log.
#include "dtrrt/runtime/node_main.hpp"
#include "localization_node.hpp"
#include "localization_params.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<localization::LocalizationNode, localization::LocalizationParams>(
      argc, argv, "localization",
      "publishes 'pose' from the simulator's 'ground_truth' with noise, latency and rate (live), records it "
      "(--record FILE) or replays a recorded log (--replay FILE [--rate R])",
      localization::bindParams,
      [](const localization::LocalizationParams& p) { return localization::validate(p); });
}
