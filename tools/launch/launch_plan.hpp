#pragma once
// A node set made ready to run: command-line overrides applied, ${...} substituted, executables found.
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"
#include "node_set.hpp"

namespace dtrrt::launch {

// What the launcher's own flags change in the file's settings.
struct Overrides {
  std::optional<int> domain;
  std::optional<std::string> ns;
  std::optional<std::string> dds;  // the default vendor; a node's own `dds` still wins
  std::optional<double> grace_period_s;
  std::optional<std::string> secure;  // DDS Security directory for every DDS node
  std::vector<std::string> sets;      // "key=value", each overriding or adding a `vars` entry (or slot entry)
  std::optional<int> robots;          // robots.count
};

struct PlannedNode {
  std::string name;
  std::filesystem::path exec_path;         // absolute, executable
  std::vector<std::string> argv;           // argv[0] is exec_path
  std::map<std::string, std::string> env;  // set on top of the launcher's environment
  std::string dds;
  std::string ready_pattern;  // empty: ready as soon as started
  std::regex ready;
  double ready_timeout_s = 0.0;
  std::vector<std::size_t> after;  // indices into LaunchPlan::nodes
  bool required = true;
  bool exit_with = false;
  int stop_signal = 2;
  std::string ns;  // the namespace it gets: the set's, or for a per_robot node its robot's joined one
  int robot = 0;   // 1..N for an instance of a per_robot node; 0 for a shared node
  // For the instances of an exit_with per_robot node, that node's name: the run ends once all have exited.
  std::string exit_group;
};

struct LaunchPlan {
  std::vector<PlannedNode> nodes;
  int domain = 0;
  std::string ns;
  double grace_period_s = 3.0;
  std::string secure;                         // absolute; empty: no DDS Security
  std::vector<std::string> robot_namespaces;  // robot k's joined namespace at k-1; empty without robots
  std::vector<std::string> warnings;
};

inline constexpr int kMaxDomain = 232;  // the largest id both vendors map to ports

Expected<LaunchPlan> makePlan(const NodeSet& set, const Overrides& overrides,
                              const std::filesystem::path& bin_dir);

// Looks for `exec`: as is when absolute; else in bin_dir, then on PATH (bare names only), then in yaml_dir.
Expected<std::filesystem::path> findExecutable(const std::string& exec, const std::filesystem::path& bin_dir,
                                               const std::filesystem::path& yaml_dir);

// The directory of the running executable (build/bin for the launcher).
std::filesystem::path ownBinDir();

}  // namespace dtrrt::launch
