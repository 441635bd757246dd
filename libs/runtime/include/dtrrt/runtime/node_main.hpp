// The main() of every node, written once: flags and YAML into the node's parameters struct, logging, the
// values in force, validation, then build the node and run it, catching whatever escapes.
//
// Params needs a `log_level` field; bind(ParamBinder&, Params&) registers its keys and validate(const
// Params&) returns Expected<void>. Node::create(params, transport) returns Expected<std::unique_ptr<Node>>,
// and Node::run() the exit code. Exit codes (services/README.md): 0 done, 1 failed while running, 2 could not
// start with what it was given (flags, config, values, files, DDS options), 3 the mission's goal was refused.
#pragma once

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <string>

#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/runtime/param_binder.hpp"
#include "dtrrt/transport/cli.hpp"

namespace dtrrt::runtime {

inline constexpr int kExitDone = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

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
      return kExitBadInput;
    }
    binder.applyFlags();
    if (!setupLogging(name, params.log_level)) spdlog::warn("unknown log_level '{}': info", params.log_level);
    spdlog::info("parameters in force: {}", binder.describe());
    if (auto err = validate(params); !err) {
      spdlog::error("bad parameters: {}", err.error());
      return kExitBadInput;
    }
    auto node = Node::create(params, transport);
    if (!node.ok()) {
      spdlog::error("cannot start: {}", node.error());
      return kExitBadInput;
    }
    return node.value()->run();
  } catch (const std::exception& e) {
    spdlog::critical("{} stopped: {}", name, e.what());
    return kExitFailed;
  }
}

}  // namespace dtrrt::runtime
