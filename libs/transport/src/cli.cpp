#include "dtrrt/transport/cli.hpp"

#include <CLI/CLI.hpp>
#include <map>
#include <string>

namespace dtrrt::transport {

void addTransportOptions(CLI::App& app, TransportOptions& options) {
  static const std::map<std::string, Vendor> kVendors{{"fastdds", Vendor::kFastDds},
                                                      {"cyclonedds", Vendor::kCycloneDds}};
  app.add_option("--dds", options.vendor, "DDS implementation: fastdds or cyclonedds")
      ->envname("DTRRT_DDS")
      ->transform(CLI::CheckedTransformer(kVendors, CLI::ignore_case))
      ->group("Transport");
  app.add_option("--domain", options.domain, "DDS domain id")
      ->envname("DTRRT_DOMAIN")
      ->check(CLI::Range(0, 232))
      ->group("Transport");
  app.add_option("--namespace", options.ns, "Topic namespace: topics are rt/<namespace>/<name>")
      ->envname("DTRRT_NAMESPACE")
      ->group("Transport");
  app.add_option("--dds-interface", options.interfaces,
                 "Also use this network interface (name or IPv4 address); default is loopback only")
      ->envname("DTRRT_DDS_INTERFACE")
      ->delimiter(',')
      ->group("Transport");
  app.add_option("--dds-peer", options.peers, "Unicast discovery peer (IPv4 address or host name)")
      ->envname("DTRRT_DDS_PEER")
      ->delimiter(',')
      ->group("Transport");
  app.add_flag("--dds-shm", options.shared_memory, "Fast DDS: add shared memory between local processes")
      ->envname("DTRRT_DDS_SHM")
      ->group("Transport");
  app.add_option("--secure", options.secure_dir,
                 "DDS Security: directory with identity_ca.pem, permissions_ca.pem, governance.p7s, "
                 "permissions.p7s and <identity>.pem/.key (scripts/make_pki.sh; SECURITY.md)")
      ->envname("DTRRT_SECURE")
      ->group("Transport");
  app.add_option("--secure-identity", options.secure_identity,
                 "DDS Security: the certificate to present from --secure DIR (default: the node's name)")
      ->envname("DTRRT_SECURE_IDENTITY")
      ->group("Transport");
}

}  // namespace dtrrt::transport
