// mapping: loads a map_server map, publishes it, folds laser scans into it and publishes the changes.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <utility>

#include "dtrrt/core/map_loader.hpp"
#include "dtrrt/services/node_runtime.hpp"
#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/participant.hpp"
#include "mapping_node.hpp"
#include "mapping_params.hpp"

namespace {

int run(int argc, char** argv) {
  using namespace dtrrt;
  CLI::App app{
      "mapping: publishes a map_server map on 'map' and the obstacles its laser scans add on 'map_updates'"};
  mapping::MappingParams params;
  transport::TransportOptions transport_options;
  transport_options.participant_name = "mapping";
  std::string config;
  app.add_option("--config", config, "YAML config file (keys as in brackets below; flags override it)");
  services::ParamBinder binder(app);
  mapping::bindParams(binder, params);
  transport::addTransportOptions(app, transport_options);
  CLI11_PARSE(app, argc, argv);

  services::setupLogging("mapping", "info");
  if (const auto error = binder.applyYaml(config); !error) {
    spdlog::error("{}", error.error());
    return 2;
  }
  binder.applyFlags();
  if (!services::setupLogging("mapping", params.log_level)) {
    spdlog::warn("unknown log_level '{}'", params.log_level);
  }
  if (const auto error = mapping::validate(params); !error) {
    spdlog::error("bad parameters: {}", error.error());
    return 2;
  }
  auto grid = core::loadMap(params.map_yaml);
  if (!grid) {
    spdlog::error("cannot load map {}: {}", params.map_yaml, grid.error());
    return 2;
  }
  auto participant = transport::Participant::create(transport_options);
  if (!participant) {
    spdlog::error("cannot start DDS: {}", participant.error());
    return 3;
  }
  spdlog::info("map {}, dds {}, domain {}, namespace '{}', hits_to_mark {}, update_period_s {}",
               params.map_yaml, transport::toString(transport_options.vendor), transport_options.domain,
               transport_options.ns, params.layer.hits_to_mark, params.update_period_s);
  mapping::ObstacleLayer layer(std::move(grid.value()), params.layer);
  mapping::MappingNode node(params, std::move(layer), std::move(participant.value()));
  if (const auto error = node.start(); !error) {
    spdlog::error("{}", error.error());
    return 3;
  }
  node.run();
  spdlog::info("stopped");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  dtrrt::services::installStopSignals();
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::critical("mapping failed: {}", e.what());
    return 1;
  }
}
