// Registers the transport flags on a CLI11 app, with environment-variable fallbacks:
//   --dds fastdds|cyclonedds (DTRRT_DDS), --domain N (DTRRT_DOMAIN), --namespace NS (DTRRT_NAMESPACE),
//   --dds-interface NAME|IPv4 (DTRRT_DDS_INTERFACE, repeatable), --dds-peer IPv4|HOST (DTRRT_DDS_PEER,
//   repeatable),
//   --dds-shm (DTRRT_DDS_SHM), --secure DIR (DTRRT_SECURE), --secure-identity NAME (DTRRT_SECURE_IDENTITY).
// Flags win over the environment; the environment wins over the defaults already in `options`.
#pragma once

#include "dtrrt/transport/options.hpp"

namespace CLI {
class App;  // CLI11 stays in cli.cpp: it is header-only and slow to compile in every file
}

namespace dtrrt::transport {

void addTransportOptions(CLI::App& app, TransportOptions& options);

}  // namespace dtrrt::transport
