// The main() of every node, written once: flags and YAML into the node's parameters struct, logging, the
// values in force, validation, then build the node and run it, catching whatever escapes.
//
// Params needs a `log_level` field; bind(ParamBinder&, Params&) registers its keys and validate(const
// Params&) returns Expected<void>. Node::create(params, transport) returns Expected<std::unique_ptr<Node>>,
// and Node::run() the exit code. Exit codes (services/README.md): 0 done, 1 failed while running, 2 could not
// start with what it was given (flags, config, values, files, DDS options), 3 the mission's goal was refused.
#pragma once

#include <spdlog/spdlog.h>

#include <exception>
#include <functional>
#include <string>

#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/runtime/param_binder.hpp"
#include "dtrrt/transport/options.hpp"

namespace dtrrt::runtime {

inline constexpr int kExitDone = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

// The flags, then --config, into whatever `bind` registers and into `transport`; `described` gets the values
// in force. Returns -1 to go on, else the exit code: 0 after --help, CLI11's code for a bad flag, kExitBadInput
// for a bad config (logged). Compiled once (node_main.cpp), so that no node's main compiles CLI11.
int parseNodeCommandLine(int argc, char** argv, const std::string& title,
                         const std::function<void(ParamBinder&)>& bind, transport::TransportOptions& transport,
                         std::string& described);

template <typename Node, typename Params, typename Bind, typename Validate>
int runNodeMain(int argc, char** argv, const std::string& name, const std::string& description, Bind bind,
                Validate validate) {
  installStopSignals();
  try {
    Params params;
    transport::TransportOptions transport;
    transport.participant_name = name;
    std::string described;
    const int code = parseNodeCommandLine(
        argc, argv, name + ": " + description, [&](ParamBinder& binder) { bind(binder, params); }, transport,
        described);
    if (code >= 0) return code;
    if (!setupLogging(name, params.log_level)) spdlog::warn("unknown log_level '{}': info", params.log_level);
    spdlog::info("parameters in force: {}", described);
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
