// The main() of a node, written once: flags and YAML into the node's parameters struct, logging, validation,
// then build the node and run it, catching whatever escapes.
//
// Params needs a `log_level` field; bind(ParamBinder&, Params&) registers its keys and validate(const Params&)
// returns an empty string or what is wrong. Node::create(params, transport) returns an Expected-like value with
// ok()/error()/value(), and Node::run() the exit code.
#pragma once

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <string>

#include "dtrrt/services/node_runtime.hpp"
#include "dtrrt/services/param_binder.hpp"
#include "dtrrt/transport/cli.hpp"

namespace dtrrt::services {

template <typename Node, typename Params, typename Bind, typename Validate>
int runNodeMain(int argc, char** argv, const std::string& name, const std::string& description, Bind bind,
                Validate validate) {
  installStopSignals();
  try {
    CLI::App app{name + ": " + description};
    std::string config;
    app.add_option("--config", config, "YAML config (keys as in the flags, with underscores)");
    Params params;
    ParamBinder binder(app);
    bind(binder, params);
    transport::TransportOptions transport;
    transport.participant_name = name;
    transport::addTransportOptions(app, transport);
    CLI11_PARSE(app, argc, argv);
    if (auto err = binder.applyYaml(config); !err) {
      spdlog::error("{}", err.error());
      return 2;
    }
    binder.applyFlags();
    setupLogging(name, params.log_level);
    if (auto err = validate(params); !err) {
      spdlog::error("bad parameters: {}", err.error());
      return 2;
    }
    auto node = Node::create(params, transport);
    if (!node.ok()) {
      spdlog::error("{}", node.error());
      return 1;
    }
    return node.value()->run();
  } catch (const std::exception& e) {
    spdlog::critical("{} stopped: {}", name, e.what());
    return 1;
  }
}

}  // namespace dtrrt::services
