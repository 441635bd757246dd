#include "dtrrt/transport/options.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <chrono>
#include <set>
#include <thread>
#include <vector>

#include "security.hpp"

namespace dtrrt::transport {

std::string_view toString(Vendor vendor) {
  return vendor == Vendor::kFastDds ? "fastdds" : "cyclonedds";
}

std::optional<Vendor> parseVendor(std::string_view text) {
  if (text == "fastdds") return Vendor::kFastDds;
  if (text == "cyclonedds") return Vendor::kCycloneDds;
  return std::nullopt;
}

namespace {

bool validNameChars(std::string_view s) {
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) return false;
  }
  return s.find("//") == std::string_view::npos;
}

struct Ipv4Interface {
  std::string name;
  std::string address;
  bool running = false;  // up, with a carrier
};

/// Every IPv4 address of this host's interfaces (empty when they cannot be listed).
std::vector<Ipv4Interface> ipv4Interfaces() {
  std::vector<Ipv4Interface> out;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return out;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    char buf[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, buf, sizeof buf);
    out.push_back({i->ifa_name, buf, (i->ifa_flags & IFF_UP) != 0 && (i->ifa_flags & IFF_RUNNING) != 0});
  }
  freeifaddrs(list);
  return out;
}

std::string_view trimSlashes(std::string_view s) {
  while (!s.empty() && s.front() == '/') s.remove_prefix(1);
  while (!s.empty() && s.back() == '/') s.remove_suffix(1);
  return s;
}

}  // namespace

Expected<std::string> topicName(std::string_view ns, std::string_view name, TopicKind kind) {
  // As in ROS 2, a name that starts with '/' is absolute: the namespace does not apply (a fleet's shared
  // topics live outside the robots' namespaces).
  const auto n = !name.empty() && name.front() == '/' ? std::string_view{} : trimSlashes(ns);
  const auto t = trimSlashes(name);
  if (t.empty()) return Error{"topic name is empty"};
  if (!validNameChars(n))
    return Error{"namespace '" + std::string(ns) + "' may hold only letters, digits, '_' and single '/'"};
  if (!validNameChars(t))
    return Error{"topic name '" + std::string(name) + "' may hold only letters, digits, '_' and single '/'"};
  const std::string path = n.empty() ? std::string(t) : std::string(n) + "/" + std::string(t);
  switch (kind) {
    case TopicKind::kTopic:
      return "rt/" + path;
    case TopicKind::kRequest:
      return "rq/" + path + "Request";
    case TopicKind::kReply:
      return "rr/" + path + "Reply";
    case TopicKind::kVerbatim:
      return std::string(t);
  }
  return Error{"unknown topic kind"};
}

Expected<std::string> localInterfaceAddress(const std::string& nameOrAddress) {
  const auto list = ipv4Interfaces();
  for (const auto& i : list) {
    if (nameOrAddress == i.name || nameOrAddress == i.address) return i.address;
  }
  std::set<std::string> known;
  for (const auto& i : list) known.insert(i.name + " " + i.address);
  std::string here;
  for (const auto& k : known) here += (here.empty() ? "" : ", ") + k;
  return Error{"network interface '" + nameOrAddress +
               "' does not exist here or has no IPv4 address (here: " + here + ")"};
}

namespace {

/// Whether the interface holding this name or address is up and has a carrier; nullopt when it is not there.
std::optional<bool> interfaceRunning(const std::string& nameOrAddress) {
  for (const auto& i : ipv4Interfaces()) {
    if (nameOrAddress == i.name || nameOrAddress == i.address) return i.running;
  }
  return std::nullopt;
}

}  // namespace

Expected<void> waitInterfaceRunning(const std::string& nameOrAddress, double wait_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(0.0, wait_s));
  bool noticed = false;
  for (;;) {
    const auto running = interfaceRunning(nameOrAddress);
    if (!running) return Error{"network interface '" + nameOrAddress + "' does not exist here"};
    if (*running) return success();
    if (Clock::now() >= deadline) {
      return Error{"network interface '" + nameOrAddress + "' is down (not up, or no carrier)"};
    }
    if (!noticed) spdlog::info("waiting for network interface '{}' to come up", nameOrAddress);
    noticed = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

Expected<std::vector<std::string>> resolvePeers(
    const std::vector<std::string>& peers,
    const std::function<Expected<std::string>(const std::string&)>& resolve,
    std::vector<std::string>* left_out) {
  std::vector<std::string> resolved;
  std::string first_error;
  for (const auto& peer : peers) {
    auto address = resolve(peer);
    if (address) {
      resolved.push_back(*address);
      continue;
    }
    if (first_error.empty()) first_error = address.error();
    if (left_out) left_out->push_back(address.error());
  }
  if (resolved.empty() && !peers.empty()) return Error{first_error};
  return resolved;
}

Expected<std::string> resolvePeer(const std::string& hostOrAddress, double wait_s) {
  in_addr literal{};
  if (inet_pton(AF_INET, hostOrAddress.c_str(), &literal) == 1) return hostOrAddress;
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(std::max(0.0, wait_s));
  auto nextNotice = Clock::now() + std::chrono::seconds(2);
  for (;;) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* found = nullptr;
    const int rc = getaddrinfo(hostOrAddress.c_str(), nullptr, &hints, &found);
    if (rc == 0 && found != nullptr) {
      char buf[INET_ADDRSTRLEN] = {};
      inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, buf, sizeof buf);
      freeaddrinfo(found);
      return std::string(buf);
    }
    // Only a name that may appear later is worth waiting for; a malformed one never will.
    const bool mayAppear = rc == EAI_NONAME || rc == EAI_AGAIN || rc == EAI_NODATA || rc == EAI_FAIL;
    if (!mayAppear || Clock::now() >= deadline) {
      return Error{"discovery peer '" + hostOrAddress + "' does not resolve to an IPv4 address (" +
                   gai_strerror(rc) + ")"};
    }
    if (Clock::now() >= nextNotice) {
      spdlog::info("waiting for discovery peer '{}' to resolve", hostOrAddress);
      nextNotice = Clock::now() + std::chrono::seconds(2);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

Expected<void> validate(const TransportOptions& options) {
  if (options.domain < 0 || options.domain > 232)
    return Error{"domain id " + std::to_string(options.domain) + " is outside 0..232"};
  if (auto t = topicName(options.ns, "x"); !t) return Error{t.error()};
  for (const auto& i : options.interfaces) {
    if (i.empty()) return Error{"an empty network interface name was given"};
    if (auto a = localInterfaceAddress(i); !a) return Error{"--dds-interface: " + a.error()};
  }
  for (const auto& p : options.peers) {
    if (p.empty()) return Error{"an empty peer address was given"};
  }
  if (options.secure_dir.empty()) {
    if (!options.secure_identity.empty()) return Error{"--secure-identity needs --secure DIR"};
    return success();
  }
  return detail::checkSecurityFiles(options);
}

}  // namespace dtrrt::transport
