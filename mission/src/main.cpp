// mission: sends a goal to the planner and follows the robot to it; the demo's and the tests' referee.
#include "dtrrt/runtime/node_main.hpp"
#include "mission_node.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<mission::MissionNode, mission::MissionParams>(
      argc, argv, "mission", "sends a goal, follows the robot, and reports whether and how it got there",
      [](runtime::ParamBinder& b, mission::MissionParams& p) { mission::bindParams(b, p); },
      [](const mission::MissionParams& p) { return mission::validate(p); });
}
