// planner_node: DT-RRT (Algorithms I and II) over DDS.
#include "dtrrt/runtime/node_main.hpp"
#include "planner_node.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return runtime::runNodeMain<planner::PlannerNode, planner::PlannerNodeParams>(
      argc, argv, "planner", "the DT-RRT kinodynamic planner, replanning at a control-cycle cadence",
      [](runtime::ParamBinder& b, planner::PlannerNodeParams& p) { planner::bindParams(b, p); },
      [](const planner::PlannerNodeParams& p) { return planner::validate(p); });
}
