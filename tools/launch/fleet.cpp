#include "fleet.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace dtrrt::launch {
namespace {

bool isPerRobot(const std::map<std::string, const NodeSpec*>& by_name, const std::string& name) {
  const auto it = by_name.find(name);
  return it != by_name.end() && it->second->per_robot;
}

// The instance names one `after` entry of a node of robot `robot` (0: a shared node) stands for.
std::vector<std::string> resolveAfter(const std::map<std::string, const NodeSpec*>& by_name,
                                      const std::string& dep, int robot, int count) {
  if (!isPerRobot(by_name, dep)) return {dep};
  if (robot > 0) return {instanceName(dep, robot)};
  std::vector<std::string> all;
  for (int k = 1; k <= count; ++k) all.push_back(instanceName(dep, k));
  return all;
}

std::string checkNamespace(const std::string& ns, int index) {
  const std::string ctx = "robots.namespace of robot " + std::to_string(index) + " is '" + ns + "': ";
  if (ns.empty()) return ctx + "it must not be empty";
  if (ns.find_first_of(" \t\n") != std::string::npos) return ctx + "it must not contain spaces";
  if (ns.front() == '/' || ns.back() == '/') return ctx + "it must not begin or end with '/'";
  return "";
}

}  // namespace

std::string instanceName(const std::string& name, int robot) {
  return name + "_" + std::to_string(robot);
}

Expected<int> robotCount(const RobotsSpec& robots, std::optional<int> override) {
  const int slots = static_cast<int>(robots.slots.size());
  const std::string source = override ? "--robots" : "robots.count";
  const int count = override ? *override : robots.count.value_or(slots > 0 ? slots : 1);
  if (count < 0 || count > kMaxRobots) {
    return Expected<int>::failure(source + " " + std::to_string(count) + " is outside 0.." +
                                  std::to_string(kMaxRobots));
  }
  if (slots > 0 && count > slots) {
    return Expected<int>::failure(source + " " + std::to_string(count) + " asks for more robots than the " +
                                  std::to_string(slots) + " entries of robots.slots");
  }
  return count;
}

Expected<std::vector<NodeInstance>> instantiateNodes(const std::vector<NodeSpec>& nodes, int count) {
  std::map<std::string, const NodeSpec*> by_name;
  for (const auto& node : nodes) by_name[node.name] = &node;
  std::vector<NodeInstance> instances;
  const auto add = [&](const NodeSpec& node, int robot) {
    NodeInstance instance{node, robot, node.name};
    instance.spec.after.clear();
    if (robot > 0) instance.spec.name = instanceName(node.name, robot);
    for (const auto& dep : node.after) {
      for (auto& name : resolveAfter(by_name, dep, robot, count))
        instance.spec.after.push_back(std::move(name));
    }
    instances.push_back(std::move(instance));
  };
  for (const auto& node : nodes) {
    if (!node.per_robot) add(node, 0);
    for (int k = 1; node.per_robot && k <= count; ++k) add(node, k);
  }
  std::map<std::string, const NodeInstance*> taken;
  for (const auto& instance : instances) {
    const auto [it, fresh] = taken.emplace(instance.spec.name, &instance);
    if (fresh) continue;
    // Shared names are unique (loadNodeSet) and per_robot ones cannot collide: one of the two is an instance.
    const NodeInstance& copy = instance.robot > 0 ? instance : *it->second;
    return Expected<std::vector<NodeInstance>>::failure(
        "robot " + std::to_string(copy.robot) + "'s instance of per_robot node '" + copy.origin +
        "' would be named '" + copy.spec.name + "', which is the name of another node");
  }
  // loadNodeSet has checked the nodes as written, which covers every count; this is cheap insurance.
  std::vector<NodeSpec> specs;
  for (const auto& instance : instances) specs.push_back(instance.spec);
  if (auto cycle = findCycle(specs); !cycle.empty()) {
    return Expected<std::vector<NodeInstance>>::failure("cycle in 'after': " + cycle);
  }
  return instances;
}

Expected<std::vector<Robot>> makeRobots(const RobotsSpec& spec, int count, const std::string& set_ns,
                                        const Variables& file_vars, const UnknownHints& hints) {
  std::vector<Robot> robots;
  std::map<std::string, int> owner_of_ns;
  for (int k = 1; k <= count; ++k) {
    Robot robot;
    robot.index = k;
    Variables vars = file_vars;
    vars["robot_index"] = std::to_string(k);
    const std::string ctx = "robots.slots[" + std::to_string(k - 1) + "].";
    const bool has_slot = static_cast<std::size_t>(k) <= spec.slots.size();
    for (const auto& [name, raw] : has_slot ? spec.slots[k - 1] : std::map<std::string, std::string>{}) {
      auto value = substitute(raw, vars, hints);
      if (!value.ok()) return Expected<std::vector<Robot>>::failure(ctx + name + ": " + value.error());
      robot.slot[name] = std::move(value).value();
    }
    Variables pattern_vars = vars;
    for (const auto& [name, value] : robot.slot) pattern_vars[name] = value;
    auto ns = substitute(spec.ns_pattern, pattern_vars, hints);
    if (!ns.ok()) return Expected<std::vector<Robot>>::failure("robots.namespace: " + ns.error());
    robot.ns = std::move(ns).value();
    if (auto bad = checkNamespace(robot.ns, k); !bad.empty())
      return Expected<std::vector<Robot>>::failure(bad);
    if (const auto [it, fresh] = owner_of_ns.emplace(robot.ns, k); !fresh) {
      return Expected<std::vector<Robot>>::failure(
          "robots " + std::to_string(it->second) + " and " + std::to_string(k) +
          " have the same namespace '" + robot.ns + "' (robots.namespace: '" + spec.ns_pattern + "')");
    }
    std::string prefix = set_ns;
    while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
    robot.joined_ns = prefix.empty() ? robot.ns : prefix + "/" + robot.ns;
    robots.push_back(std::move(robot));
  }
  return robots;
}

}  // namespace dtrrt::launch
