#include "dtrrt/services/param_binder.hpp"

#include <algorithm>

namespace dtrrt::services {

namespace {

// Walks a dotted path through const nodes (operator[] on a const node never inserts, and no Node is
// assigned to, because yaml-cpp's assignment writes into the tree instead of rebinding).
YAML::Node lookupFrom(const YAML::Node& node, const std::string& key, std::size_t start) {
  if (!node.IsMap()) {
    return YAML::Node();
  }
  const std::size_t dot = key.find('.', start);
  const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
  const YAML::Node child = node[part];
  if (!child.IsDefined() || dot == std::string::npos) {
    return child;
  }
  return lookupFrom(child, key, dot + 1);
}

YAML::Node lookup(const YAML::Node& root, const std::string& key) {
  return lookupFrom(root, key, 0);
}

}  // namespace

std::string ParamBinder::derivedFlag(const std::string& key) {
  std::string flag = "--" + key;
  std::replace(flag.begin(), flag.end(), '.', '-');
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

void ParamBinder::collectLeaves(const YAML::Node& node, const std::string& prefix,
                                std::vector<std::string>& out) const {
  // A map whose own path is a registered key is a value (none are today), not a section.
  if (!node.IsMap() || keys_.count(prefix) > 0) {
    out.push_back(prefix);
    return;
  }
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    collectLeaves(kv.second, prefix.empty() ? name : prefix + "." + name, out);
  }
}

Expected<void> ParamBinder::applyYaml(const std::string& path) {
  if (path.empty()) {
    return {};
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return Error{"cannot read config " + path + ": " + e.what()};
  }
  if (root.IsNull()) {
    return {};  // an empty file keeps the defaults
  }
  if (!root.IsMap()) {
    return Error{"config " + path + " is not a YAML mapping"};
  }
  std::vector<std::string> leaves;
  collectLeaves(root, "", leaves);
  for (const auto& leaf : leaves) {
    if (keys_.count(leaf) == 0) {
      return Error{"config " + path + ": unknown key '" + leaf + "'"};
    }
  }
  for (const auto& b : bindings_) {
    const YAML::Node node = lookup(root, b.key);
    if (!node.IsDefined() || node.IsNull()) {
      continue;
    }
    std::string error;
    b.from_yaml(node, error);
    if (!error.empty()) {
      return Error{"config " + path + ": " + error};
    }
  }
  return {};
}

void ParamBinder::applyFlags() {
  for (const auto& b : bindings_) {
    b.from_flag();
  }
}

}  // namespace dtrrt::services
