// Which DDS, which domain, which namespace, which network. Loopback only unless told otherwise.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dtrrt/expected.hpp"

namespace dtrrt::transport {

enum class Vendor { kFastDds, kCycloneDds };

std::string_view toString(Vendor vendor);                  // "fastdds" / "cyclonedds"
std::optional<Vendor> parseVendor(std::string_view text);  // accepts "fastdds", "cyclonedds"

struct TransportOptions {
  Vendor vendor = Vendor::kFastDds;
  int domain = 0;  // DDS domain id, 0..232
  std::string ns;  // topic namespace: "" gives rt/<name>, "robot1" gives rt/robot1/<name>
  // Network opt-in. Empty means loopback only. Entries are interface names ("eth0") or IPv4 addresses;
  // loopback stays enabled as well.
  std::vector<std::string> interfaces;
  // Unicast discovery peers, added to multicast discovery: IPv4 addresses or host names (a compose service
  // name, a DNS name), resolved when the participant is made.
  std::vector<std::string> peers;
  // How long to keep retrying a peer name that does not resolve yet (a peer container not started yet).
  double peer_resolve_wait_s = 15.0;
  // How long to wait for an opted-in interface that exists but is not up and running yet (a robot whose
  // network comes up after its nodes): Fast DDS 2.9.1 leaves out an interface that is down when the
  // participant is made, and never hears a peer on it.
  double interface_wait_s = 15.0;
  bool shared_memory = false;  // Fast DDS only: add the shared-memory transport between local processes
  std::string participant_name = "dtrrt";
  // Publish ros_discovery_info, so that `ros2 node list` shows this process as the node participant_name.
  bool ros_graph = true;
  // DDS Security (both vendors' builtin plugins): empty means none. The directory holds identity_ca.pem,
  // permissions_ca.pem, governance.p7s, permissions.p7s and <identity>.pem/<identity>.key, as
  // scripts/make_pki.sh makes them (SECURITY.md).
  std::string secure_dir;
  // The certificate to use from secure_dir; empty means participant_name (the node's own name).
  std::string secure_identity;
};

// Checks ranges and names; the message names the bad field. With secure_dir, also every security file: that
// it is there, parses, and that the certificate, key and documents belong together (the message names the
// file), so that a node refuses to start with a reason instead of the vendor's log line or a silent no-match.
Expected<void> validate(const TransportOptions& options);
// The IPv4 address of a local interface given by name or by one of its addresses. An interface that does not
// exist here is an error naming it and the interfaces there are: Fast DDS 2.9.1 silently falls back to
// another address when its whitelist matches nothing, so an unknown --dds-interface must never reach it.
Expected<std::string> localInterfaceAddress(const std::string& nameOrAddress);

// Waits up to `wait_s` until the interface (name or address) is up with a carrier; an error names it if not.
Expected<void> waitInterfaceRunning(const std::string& nameOrAddress, double wait_s);

// The IPv4 address of a discovery peer given as an address or a host name. A name that does not resolve is
// retried for up to `wait_s` (compose registers a service name only once its container runs), then an error
// naming it.
Expected<std::string> resolvePeer(const std::string& hostOrAddress, double wait_s);

// The addresses of the peers that `resolve` resolves, in order. A peer that does not (a container's DNS name
// while the engine is slow to register it) is left out, its error added to `left_out`, as long as another
// resolves: that peer still finds this node through its own peer list, and one name does not keep the node
// down. An error when none resolves.
Expected<std::vector<std::string>> resolvePeers(
    const std::vector<std::string>& peers,
    const std::function<Expected<std::string>(const std::string&)>& resolve,
    std::vector<std::string>* left_out = nullptr);

// What a DDS topic carries, which sets its ROS 2 prefix and suffix: a topic "rt/<ns>/<name>", a service's
// requests "rq/<ns>/<name>Request" and replies "rr/<ns>/<name>Reply", or a name used as it is, outside every
// namespace (ROS 2's own "ros_discovery_info").
enum class TopicKind { kTopic, kRequest, kReply, kVerbatim };

// "rt/<ns>/<name>" with the namespace's leading and trailing slashes trimmed, or "rt/<name>" for an absolute
// name ("/fleet/bodies"), as ROS 2 resolves names (other prefixes by kind); an error names what is wrong.
Expected<std::string> topicName(std::string_view ns, std::string_view name,
                                TopicKind kind = TopicKind::kTopic);

}  // namespace dtrrt::transport
