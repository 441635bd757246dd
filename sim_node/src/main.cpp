// sim_node: the simulated world and robot base: cmd_vel in, odometry, tf, scan and the truth out.
#include "dtrrt/runtime/node_main.hpp"
#include "sim_node.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<sim::SimNode, sim::SimParams>(
      argc, argv, "sim_node", "the simulated world and a differential-drive base that takes cmd_vel",
      [](runtime::ParamBinder& b, sim::SimParams& p) { sim::bindParams(b, p); },
      [](const sim::SimParams& p) { return sim::validate(p); });
}
