// planner_node: DT-RRT (Algorithms I and II) over DDS.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "dtrrt/services/node_runtime.hpp"
#include "dtrrt/services/param_binder.hpp"
#include "dtrrt/transport/cli.hpp"
#include "planner_node.hpp"

int main(int argc, char** argv) {
  dtrrt::services::installStopSignals();
  try {
    CLI::App app{"planner_node: the DT-RRT kinodynamic planner, replanning at a control-cycle cadence"};
    std::string config;
    app.add_option("--config", config, "YAML config (keys as in the flags, with underscores)");
    dtrrt::planner::PlannerNodeParams params;
    dtrrt::services::ParamBinder binder(app);
    dtrrt::planner::bindParams(binder, params);
    dtrrt::transport::TransportOptions transport;
    transport.participant_name = "planner_node";
    dtrrt::transport::addTransportOptions(app, transport);
    CLI11_PARSE(app, argc, argv);
    if (std::string err = binder.applyYaml(config); !err.empty()) {
      spdlog::error("{}", err);
      return 2;
    }
    binder.applyFlags();
    dtrrt::services::setupLogging("planner", params.log_level);
    if (std::string err = dtrrt::planner::validate(params); !err.empty()) {
      spdlog::error("bad parameters: {}", err);
      return 2;
    }
    auto node = dtrrt::planner::PlannerNode::create(params, transport);
    if (!node) {
      spdlog::error("{}", node.error());
      return 1;
    }
    return node.value()->run();
  } catch (const std::exception& e) {
    spdlog::critical("planner_node stopped: {}", e.what());
    return 1;
  }
}
