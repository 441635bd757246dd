#include "participant_qos.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <net/if.h>

#include <memory>
#include <string>

#include "../security.hpp"

namespace dtrrt::transport::fast {
namespace {

bool isIpv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// RTPS well-known ports (spec 9.6.1.1): PB 7400, DG 250, PG 2, d0 0, d1 10.
uint32_t metaMulticastPort(int domain) {
  return 7400 + 250 * domain;
}
uint32_t metaUnicastPort(int domain, int participant_id) {
  return 7400 + 250 * domain + 10 + 2 * participant_id;
}

void addPeers(eprosima::fastdds::dds::DomainParticipantQos& pq, const TransportOptions& o) {
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  auto& peers = pq.wire_protocol().builtin.initialPeersList;
  // Setting initial peers replaces the defaults, so keep multicast and local unicast discovery too.
  Locator_t mc;
  IPLocator::setIPv4(mc, "239.255.0.1");
  mc.port = metaMulticastPort(o.domain);
  peers.push_back(mc);
  std::vector<std::string> hosts = o.peers;
  hosts.push_back("127.0.0.1");
  for (const auto& host : hosts) {
    for (int id = 0; id < 10; ++id) {
      Locator_t l;
      IPLocator::setIPv4(l, host);
      l.port = metaUnicastPort(o.domain, id);
      peers.push_back(l);
    }
  }
}

// The builtin plugins (Debian's libfastrtps is built with them) and the files of --secure DIR. Fast DDS reads
// "file://" + path, so an absolute path gives file:///...
void addSecurity(eprosima::fastdds::dds::DomainParticipantQos& pq, const TransportOptions& o) {
  const auto f = detail::securityFiles(o);
  auto& props = pq.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.identity_ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.permissions_ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

Expected<eprosima::fastdds::dds::DomainParticipantQos> participantQos(const TransportOptions& o) {
  using namespace eprosima::fastdds::rtps;
  eprosima::fastdds::dds::DomainParticipantQos pq;
  pq.name(o.participant_name);
  pq.transport().use_builtin_transports = false;
  if (o.shared_memory) {
    auto shm = std::make_shared<SharedMemTransportDescriptor>();
    shm->segment_size(4 * 1024 * 1024);
    pq.transport().user_transports.push_back(shm);
  }
  auto udp = std::make_shared<UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  for (const auto& i : o.interfaces) {
    auto addr = localInterfaceAddress(i);  // Fast DDS 2.9 whitelists addresses, not names
    if (!addr) return Error{addr.error()};
    udp->interfaceWhiteList.push_back(addr.value());
  }
  // Maps arrive as bursts of 64 KB fragments; small socket buffers drop them and wait for repair.
  udp->sendBufferSize = 4 * 1024 * 1024;
  udp->receiveBufferSize = 4 * 1024 * 1024;
  pq.transport().user_transports.push_back(udp);
  for (const auto& p : o.peers) {
    if (!isIpv4(p)) return Error{"peer '" + p + "' is not an IPv4 address"};
  }
  if (!o.peers.empty()) addPeers(pq, o);
  if (!o.secure_dir.empty()) addSecurity(pq, o);
  // Dead participants are noticed in seconds rather than the default 20 s.
  pq.wire_protocol().builtin.discovery_config.leaseDuration = toDuration(std::chrono::seconds(10));
  pq.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      toDuration(std::chrono::seconds(2));
  return pq;
}

}  // namespace dtrrt::transport::fast
