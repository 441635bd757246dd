// controller_node: the robot's onboard controller. trajectory in, cmd_vel out.
#include "controller_node.hpp"
#include "dtrrt/runtime/node_main.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<controller::ControllerNode, controller::ControllerNodeParams>(
      argc, argv, "controller",
      "onboard trajectory controller: follows the planner's trajectory, sends cmd_vel",
      [](runtime::ParamBinder& b, controller::ControllerNodeParams& p) { controller::bindParams(b, p); },
      [](const controller::ControllerNodeParams& p) { return controller::validate(p); });
}
