#include "dtrrt/runtime/node_main.hpp"

#include <CLI/CLI.hpp>

#include "dtrrt/transport/cli.hpp"

namespace dtrrt::runtime {

int parseNodeCommandLine(int argc, char** argv, const std::string& title,
                         const std::function<void(ParamBinder&)>& bind, transport::TransportOptions& transport,
                         std::string& described) {
  CLI::App app{title};
  std::string config;
  app.add_option("--config", config, "YAML config (keys as in the flags, with underscores)");
  ParamBinder binder(app);
  bind(binder);
  transport::addTransportOptions(app, transport);
  CLI11_PARSE(app, argc, argv);
  if (auto err = binder.applyYaml(config); !err) {
    spdlog::error("{}", err.error());
    return kExitBadInput;
  }
  binder.applyFlags();
  described = binder.describe();
  return -1;
}

}  // namespace dtrrt::runtime
