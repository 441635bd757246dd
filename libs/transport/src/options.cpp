#include "dtrrt/transport/options.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>

#include <cctype>
#include <set>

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

std::string_view trimSlashes(std::string_view s) {
  while (!s.empty() && s.front() == '/') s.remove_prefix(1);
  while (!s.empty() && s.back() == '/') s.remove_suffix(1);
  return s;
}

}  // namespace

Expected<std::string> topicName(std::string_view ns, std::string_view name) {
  const auto n = trimSlashes(ns);
  const auto t = trimSlashes(name);
  if (t.empty()) return Error{"topic name is empty"};
  if (!validNameChars(n))
    return Error{"namespace '" + std::string(ns) + "' may hold only letters, digits, '_' and single '/'"};
  if (!validNameChars(t))
    return Error{"topic name '" + std::string(name) + "' may hold only letters, digits, '_' and single '/'"};
  return n.empty() ? "rt/" + std::string(t) : "rt/" + std::string(n) + "/" + std::string(t);
}

Expected<std::string> localInterfaceAddress(const std::string& nameOrAddress) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return Error{"cannot list the network interfaces"};
  std::string found;
  std::set<std::string> known;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    char buf[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr, buf, sizeof buf);
    known.insert(std::string(i->ifa_name) + " " + buf);
    if (found.empty() && (nameOrAddress == i->ifa_name || nameOrAddress == buf)) found = buf;
  }
  freeifaddrs(list);
  if (!found.empty()) return found;
  std::string here;
  for (const auto& k : known) here += (here.empty() ? "" : ", ") + k;
  return Error{"network interface '" + nameOrAddress +
               "' does not exist here or has no IPv4 address (here: " + here + ")"};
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
  return success();
}

}  // namespace dtrrt::transport
