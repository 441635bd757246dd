// sim_node: the robot simulator with its onboard controller.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "dtrrt/services/node_runtime.hpp"
#include "dtrrt/services/param_binder.hpp"
#include "dtrrt/transport/cli.hpp"
#include "sim_node.hpp"

int main(int argc, char** argv) {
  dtrrt::services::installStopSignals();
  try {
    CLI::App app{"sim_node: differential-drive robot simulator with its onboard trajectory controller"};
    std::string config;
    app.add_option("--config", config, "YAML config (keys as in the flags, with underscores)");
    dtrrt::sim::SimParams params;
    dtrrt::services::ParamBinder binder(app);
    dtrrt::sim::bindParams(binder, params);
    dtrrt::transport::TransportOptions transport;
    transport.participant_name = "sim_node";
    dtrrt::transport::addTransportOptions(app, transport);
    CLI11_PARSE(app, argc, argv);
    if (std::string err = binder.applyYaml(config); !err.empty()) {
      spdlog::error("{}", err);
      return 2;
    }
    binder.applyFlags();
    dtrrt::services::setupLogging("sim_node", params.log_level);
    if (std::string err = dtrrt::sim::validate(params); !err.empty()) {
      spdlog::error("bad parameters: {}", err);
      return 2;
    }
    auto node = dtrrt::sim::SimNode::create(params, transport);
    if (!node) {
      spdlog::error("{}", node.error());
      return 1;
    }
    return node.value()->run();
  } catch (const std::exception& e) {
    spdlog::critical("sim_node stopped: {}", e.what());
    return 1;
  }
}
