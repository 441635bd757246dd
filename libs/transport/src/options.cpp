#include "dtrrt/transport/options.hpp"

#include <cctype>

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

Expected<void> validate(const TransportOptions& options) {
  if (options.domain < 0 || options.domain > 232)
    return Error{"domain id " + std::to_string(options.domain) + " is outside 0..232"};
  if (auto t = topicName(options.ns, "x"); !t) return Error{t.error()};
  for (const auto& i : options.interfaces) {
    if (i.empty()) return Error{"an empty network interface name was given"};
  }
  for (const auto& p : options.peers) {
    if (p.empty()) return Error{"an empty peer address was given"};
  }
  return success();
}

}  // namespace dtrrt::transport
