// planner_node: DT-RRT (Algorithms I and II) over DDS.
#include "dtrrt/services/node_main.hpp"
#include "planner_node.hpp"

int main(int argc, char** argv) {
  using namespace dtrrt;
  return services::runNodeMain<planner::PlannerNode, planner::PlannerNodeParams>(
      argc, argv, "planner", "the DT-RRT kinodynamic planner, replanning at a control-cycle cadence",
      [](services::ParamBinder& b, planner::PlannerNodeParams& p) { planner::bindParams(b, p); },
      [](const planner::PlannerNodeParams& p) { return planner::validate(p); });
}
