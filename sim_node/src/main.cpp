// sim_node: the robot simulator with its onboard controller.
#include "dtrrt/runtime/node_main.hpp"
#include "sim_node.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<sim::SimNode, sim::SimParams>(
      argc, argv, "sim_node", "differential-drive robot simulator with its onboard trajectory controller",
      [](runtime::ParamBinder& b, sim::SimParams& p) { sim::bindParams(b, p); },
      [](const sim::SimParams& p) { return sim::validate(p); });
}
