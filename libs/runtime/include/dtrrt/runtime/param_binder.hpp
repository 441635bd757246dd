// One list of parameters per node, written once: each entry names its YAML key, its flag and its help, and
// points at the field of the node's parameters struct, whose in-class initialisers are the defaults.
//
// Order of precedence: defaults < YAML file (--config) < flags. Unknown YAML keys and values of the wrong
// type are errors that name the key, so a typo in a config never silently falls back to a default.
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"

// CLI11 and yaml-cpp stay in param_binder.cpp: CLI11 is header-only, and every file that included it spent
// about 20 s compiling it again.
namespace CLI {
class App;
}
namespace YAML {
class Node;
}

namespace dtrrt::runtime {

class ParamBinder {
 public:
  explicit ParamBinder(CLI::App& app) : app_(app) {}

  // key: YAML path with dots ("layer.hits_to_mark"); flag: "--x" or empty to derive "--layer-hits-to-mark".
  // T is one of bool, int, unsigned, long, unsigned long, long long, unsigned long long, double, float or
  // std::string (instantiated in param_binder.cpp).
  template <typename T>
  void add(const std::string& key, T& field, const std::string& help, const std::string& flag = {});

  // A flag naming a YAML file of one section's keys (e.g. --planner-params for the "planner." keys). The
  // file holds the keys at its top level, or under a top-level `section:` (then its other keys are ignored,
  // so a robot file with a `planner:` block will do). Applied after --config, so it wins over it.
  void addSectionFile(const std::string& flag, const std::string& section, std::string& path,
                      const std::string& help);

  // Reads the YAML file (if path is not empty), then the section files, into the fields. Unknown keys and
  // values of the wrong type are errors that name the key and the file.
  Expected<void> applyYaml(const std::string& path);
  // Copies the values of the flags that were given over whatever the YAML set.
  void applyFlags();
  // "key=value" for every parameter, in the order they were bound: what the node logs at start-up.
  std::string describe() const;

 private:
  struct Binding {
    std::string key;
    std::function<void(const YAML::Node&, std::string&)> from_yaml;
    std::function<void()> from_flag;
    std::function<std::string()> show;
  };
  struct SectionFile {
    std::string section;
    std::string* path;
  };
  Expected<void> applyTree(const YAML::Node& root, const std::string& prefix, const std::string& path);

  static std::string derivedFlag(const std::string& key);
  void collectLeaves(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) const;

  CLI::App& app_;
  std::set<std::string> keys_;
  std::vector<Binding> bindings_;
  std::vector<SectionFile> sections_;
};

}  // namespace dtrrt::runtime
