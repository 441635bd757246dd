#pragma once
// A fleet of robots from one node set: how many, what each robot's namespace and slot variables are, and the
// per_robot nodes instantiated once per robot with `after` resolved between the instances.
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/expected.hpp"
#include "node_set.hpp"
#include "substitute.hpp"

namespace dtrrt::launch {

// One node as the supervisor will run it: a shared node as written, or robot k's copy of a per_robot one.
struct NodeInstance {
  NodeSpec spec;       // name: "<name>_<k>" for a per_robot node; after: names of instances
  int robot = 0;       // 1..N for a per_robot node; 0 for a shared one
  std::string origin;  // the node's name in the file
};

struct Robot {
  int index = 0;          // 1-based: ${robot_index}
  std::string ns;         // its own namespace, e.g. "robot1": ${robot}
  std::string joined_ns;  // the set's namespace and ns joined by '/': ${namespace} of its nodes
  Variables slot;         // its slot's entries, substituted
};

// "sim", 2 -> "sim_2".
std::string instanceName(const std::string& name, int robot);

// robots.count, or --robots when given, checked against 0..kMaxRobots and against the number of slots.
Expected<int> robotCount(const RobotsSpec& robots, std::optional<int> override);

// Each shared node once and each per_robot node `count` times, in the file's order (a per_robot node's
// instances in robot order). A per_robot node's `after: [x]` means x_k of its own robot when x is per_robot,
// else the shared x; a shared node's `after: [x]` with x per_robot means every x_1..x_N. With count 0 the
// per_robot nodes, and `after` entries naming them, are gone. Fails when an instance's name is taken.
Expected<std::vector<NodeInstance>> instantiateNodes(const std::vector<NodeSpec>& nodes, int count);

// The robots 1..count. Slot values and the namespace pattern are substituted with `file_vars` (built-ins and
// `vars` as every node of the set sees them, without ${namespace}) and ${robot_index}; the pattern also sees
// the robot's slot entries. Namespaces must come out non-empty, without spaces or a leading/trailing '/', and
// different for every robot.
Expected<std::vector<Robot>> makeRobots(const RobotsSpec& robots, int count, const std::string& set_ns,
                                        const Variables& file_vars, const UnknownHints& hints);

// The built-in variables only a per_robot node has.
inline const std::vector<std::string>& robotBuiltins() {
  static const std::vector<std::string> names{"robot", "robot_index"};
  return names;
}

}  // namespace dtrrt::launch
