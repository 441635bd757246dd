// mission: sends a goal to the planner and follows the robot to it; the demo's and the tests' referee.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "dtrrt/services/node_runtime.hpp"
#include "dtrrt/services/param_binder.hpp"
#include "dtrrt/transport/cli.hpp"
#include "mission_node.hpp"

int main(int argc, char** argv) {
  dtrrt::services::installStopSignals();
  try {
    CLI::App app{"mission: sends a goal, follows the robot, and reports whether and how it got there"};
    std::string config;
    app.add_option("--config", config, "YAML config (keys as in the flags, with underscores)");
    dtrrt::mission::MissionParams params;
    dtrrt::services::ParamBinder binder(app);
    dtrrt::mission::bindParams(binder, params);
    dtrrt::transport::TransportOptions transport;
    transport.participant_name = "mission";
    dtrrt::transport::addTransportOptions(app, transport);
    CLI11_PARSE(app, argc, argv);
    if (std::string err = binder.applyYaml(config); !err.empty()) {
      spdlog::error("{}", err);
      return 2;
    }
    binder.applyFlags();
    dtrrt::services::setupLogging("mission", params.log_level);
    if (std::string err = dtrrt::mission::validate(params); !err.empty()) {
      spdlog::error("bad parameters: {}", err);
      return 2;
    }
    auto node = dtrrt::mission::MissionNode::create(params, transport);
    if (!node) {
      spdlog::error("{}", node.error());
      return 1;
    }
    return node.value()->run();
  } catch (const std::exception& e) {
    spdlog::critical("mission stopped: {}", e.what());
    return 1;
  }
}
