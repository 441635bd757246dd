// navigator: Nav2's NavigateToPose and NavigateThroughPoses actions, so that rviz2's Nav2 panel and
// nav2_simple_commander drive this stack as they drive Nav2.
#include "dtrrt/runtime/node_main.hpp"
#include "navigator_node.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<navigator::NavigatorNode, navigator::NavigatorParams>(
      argc, argv, "navigator", "Nav2's navigation actions in front of the planner",
      [](runtime::ParamBinder& b, navigator::NavigatorParams& p) { navigator::bindParams(b, p); },
      [](const navigator::NavigatorParams& p) { return navigator::validate(p); });
}
