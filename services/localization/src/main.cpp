// localization: a pose estimate from the simulator's ground truth (live), recorded or replayed from a log.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "dtrrt/services/node_runtime.hpp"
#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/participant.hpp"
#include "live_localization.hpp"
#include "localization_params.hpp"

namespace {

int run(int argc, char** argv) {
  using namespace dtrrt;
  CLI::App app{
      "localization: publishes 'pose' from the simulator's 'ground_truth' with noise, latency and rate "
      "(live), records it (--record FILE) or replays a recorded log (--replay FILE [--rate R])"};
  localization::LocalizationParams params;
  transport::TransportOptions transport_options;
  transport_options.participant_name = "localization";
  std::string config;
  app.add_option("--config", config, "YAML config file (keys as in brackets below; flags override it)");
  services::ParamBinder binder(app);
  localization::bindParams(binder, params);
  transport::addTransportOptions(app, transport_options);
  CLI11_PARSE(app, argc, argv);

  services::setupLogging("localization", "info");
  if (const auto error = binder.applyYaml(config); !error) {
    spdlog::error("{}", error.error());
    return 2;
  }
  binder.applyFlags();
  if (!services::setupLogging("localization", params.log_level)) {
    spdlog::warn("unknown log_level '{}'", params.log_level);
  }
  if (const auto error = localization::validate(params); !error) {
    spdlog::error("bad parameters: {}", error.error());
    return 2;
  }
  auto participant = transport::Participant::create(transport_options);
  if (!participant) {
    spdlog::error("cannot start DDS: {}", participant.error());
    return 3;
  }
  spdlog::info("dds {}, domain {}, namespace '{}'", transport::toString(transport_options.vendor),
               transport_options.domain, transport_options.ns);
  if (!params.replay_file.empty()) {
    return localization::runReplay(params, *participant.value());
  }
  localization::LiveLocalization node(params, std::move(participant.value()));
  if (const auto error = node.start(); !error) {
    spdlog::error("{}", error.error());
    return 3;
  }
  node.run();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dtrrt::services::installStopSignals();
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::critical("localization failed: {}", e.what());
    return 1;
  }
}
