#include "dtrrt/runtime/param_binder.hpp"

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <sstream>

namespace dtrrt::runtime {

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

namespace {

template <typename T>
std::string show(const T& value) {
  std::ostringstream os;
  os << std::boolalpha << value;
  const std::string s = os.str();
  return s.empty() ? "\"\"" : s;
}

}  // namespace

template <typename T>
void ParamBinder::add(const std::string& key, T& field, const std::string& help, const std::string& flag) {
  auto staged = std::make_shared<T>(field);
  CLI::Option* opt = app_.add_option(flag.empty() ? derivedFlag(key) : flag, *staged,
                                     help + " [" + key + ", default " + show(field) + "]");
  keys_.insert(key);
  bindings_.push_back({key,
                       [&field, key](const YAML::Node& node, std::string& error) {
                         try {
                           field = node.as<T>();
                         } catch (const YAML::Exception&) {
                           error = "config key '" + key + "' has a value of the wrong type";
                         }
                       },
                       [&field, staged, opt] {
                         if (opt->count() > 0) {
                           field = *staged;
                         }
                       },
                       [&field] { return show(field); }});
}

#define DTRRT_PARAM_BINDER_ADD(T) \
  template void ParamBinder::add<T>(const std::string&, T&, const std::string&, const std::string&);
DTRRT_PARAM_BINDER_ADD(bool)
DTRRT_PARAM_BINDER_ADD(int)
DTRRT_PARAM_BINDER_ADD(unsigned)
DTRRT_PARAM_BINDER_ADD(long)
DTRRT_PARAM_BINDER_ADD(unsigned long)
DTRRT_PARAM_BINDER_ADD(long long)
DTRRT_PARAM_BINDER_ADD(unsigned long long)
DTRRT_PARAM_BINDER_ADD(double)
DTRRT_PARAM_BINDER_ADD(float)
DTRRT_PARAM_BINDER_ADD(std::string)
#undef DTRRT_PARAM_BINDER_ADD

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

namespace {

Expected<YAML::Node> loadMapping(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    return Error{"cannot read config " + path + ": " + e.what()};
  }
  if (!root.IsNull() && !root.IsMap()) return Error{"config " + path + " is not a YAML mapping"};
  return root;
}

}  // namespace

void ParamBinder::addSectionFile(const std::string& flag, const std::string& section, std::string& path,
                                 const std::string& help) {
  app_.add_option(flag, path, help + " [keys of '" + section + ".']");
  sections_.push_back({section, &path});
}

Expected<void> ParamBinder::applyTree(const YAML::Node& root, const std::string& prefix,
                                      const std::string& path) {
  if (root.IsNull()) {
    return {};  // an empty file keeps the defaults
  }
  std::vector<std::string> leaves;
  collectLeaves(root, prefix, leaves);
  for (const auto& leaf : leaves) {
    if (keys_.count(leaf) == 0) {
      return Error{"config " + path + ": unknown key '" + leaf + "'"};
    }
  }
  for (const auto& b : bindings_) {
    if (!prefix.empty() && b.key.rfind(prefix + ".", 0) != 0) continue;
    const YAML::Node node = lookup(root, prefix.empty() ? b.key : b.key.substr(prefix.size() + 1));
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

Expected<void> ParamBinder::applyYaml(const std::string& path) {
  if (!path.empty()) {
    auto root = loadMapping(path);
    if (!root) return Error{root.error()};
    if (auto applied = applyTree(*root, "", path); !applied) return applied;
  }
  for (const auto& s : sections_) {
    if (s.path->empty()) continue;
    auto root = loadMapping(*s.path);
    if (!root) return Error{root.error()};
    const YAML::Node tree = root->IsMap() && (*root)[s.section] ? (*root)[s.section] : *root;
    if (!tree.IsNull() && !tree.IsMap())
      return Error{"config " + *s.path + ": '" + s.section + "' is not a mapping"};
    if (auto applied = applyTree(tree, s.section, *s.path); !applied) return applied;
  }
  return {};
}

std::string ParamBinder::describe() const {
  std::string out;
  for (const auto& b : bindings_) out += (out.empty() ? "" : ", ") + b.key + "=" + b.show();
  return out;
}

void ParamBinder::applyFlags() {
  for (const auto& b : bindings_) {
    b.from_flag();
  }
}

}  // namespace dtrrt::runtime
