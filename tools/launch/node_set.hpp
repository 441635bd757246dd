#pragma once
// The node-set file as written: what tools/launch/README.md documents, before substitution and path look-up.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"

namespace dtrrt::launch {

struct NodeSpec {
  std::string name;
  std::string exec;
  std::vector<std::string> args;
  std::optional<std::string> dds;  // unset: the node set's vendor
  std::map<std::string, std::string> env;
  std::optional<std::string> ready;  // regex searched in each output line; unset: ready once started
  double ready_timeout_s = 0.0;      // 0: wait for ever
  std::vector<std::string> after;
  bool required = true;
  bool exit_with = false;
  bool transport_args = true;
  int stop_signal = 2;     // SIGINT
  bool per_robot = false;  // one instance per robot, named <name>_<k>, in the robot's namespace
};

inline constexpr int kMaxRobots = 64;

// The `robots:` block: how many robots the per_robot nodes are started for, and what sets each apart.
struct RobotsSpec {
  std::optional<int> count;                               // unset: the number of slots, or 1 without slots
  std::string ns_pattern = "robot${robot_index}";         // each robot's own namespace
  std::vector<std::map<std::string, std::string>> slots;  // robot k's extra ${...} variables; may be empty
};

struct NodeSet {
  int domain = 0;
  std::string ns;
  std::string dds = "fastdds";
  double grace_period_s = 3.0;
  std::map<std::string, std::string> vars;
  std::string secure;  // DDS Security directory for every DDS node (--secure DIR); empty: none
  std::vector<NodeSpec> nodes;
  RobotsSpec robots;
  std::filesystem::path yaml_dir;     // absolute
  std::vector<std::string> warnings;  // unknown keys and the like; loading still succeeded
};

// Reads and checks a node-set file: structure, types, duplicate names, `after` naming known nodes, no cycle.
// Nodes are checked as written: a cycle through per_robot nodes is one for any robot count.
Expected<NodeSet> loadNodeSet(const std::filesystem::path& file);

// The same from text (tests); `yaml_dir` stands for the file's directory.
Expected<NodeSet> parseNodeSet(const std::string& text, const std::filesystem::path& yaml_dir);

// Empty when `after` has no cycle, else the names along one cycle, e.g. "a -> b -> a".
std::string findCycle(const std::vector<NodeSpec>& nodes);

bool isKnownVendor(const std::string& dds);

}  // namespace dtrrt::launch
