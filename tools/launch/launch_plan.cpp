#include "launch_plan.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <sstream>

#include "fleet.hpp"
#include "substitute.hpp"

namespace dtrrt::launch {
namespace {

namespace fs = std::filesystem;

bool isExecutableFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

std::vector<fs::path> pathDirs() {
  std::vector<fs::path> dirs;
  const char* path = std::getenv("PATH");
  std::stringstream in(path ? path : "");
  for (std::string dir; std::getline(in, dir, ':');) dirs.emplace_back(dir.empty() ? "." : dir);
  return dirs;
}

// Applies --domain/--namespace/--dds/--grace/--set to a copy of the file's settings.
Expected<NodeSet> applyOverrides(NodeSet set, const Overrides& overrides) {
  if (overrides.domain) set.domain = *overrides.domain;
  if (overrides.ns) set.ns = *overrides.ns;
  if (overrides.dds) set.dds = *overrides.dds;
  if (overrides.grace_period_s) set.grace_period_s = *overrides.grace_period_s;
  if (set.domain < 0 || set.domain > kMaxDomain) {
    return Expected<NodeSet>::failure("domain " + std::to_string(set.domain) + " is outside 0.." +
                                      std::to_string(kMaxDomain));
  }
  if (!isKnownVendor(set.dds)) {
    return Expected<NodeSet>::failure("dds must be fastdds or cyclonedds, got '" + set.dds + "'");
  }
  for (const auto& kv : overrides.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      return Expected<NodeSet>::failure("--set expects key=value, got '" + kv + "'");
    }
    const std::string key = kv.substr(0, eq);
    const bool in_a_slot = std::any_of(set.robots.slots.begin(), set.robots.slots.end(),
                                       [&](const auto& slot) { return slot.count(key) > 0; });
    if (!set.vars.count(key) && !in_a_slot) {
      set.warnings.push_back("--set " + key + ": not declared under 'vars:' or in robots.slots");
    }
    set.vars[key] = kv.substr(eq + 1);
  }
  return set;
}

Variables builtinVariables(const NodeSet& set, const fs::path& bin_dir) {
  return {{"domain", std::to_string(set.domain)},
          {"namespace", set.ns},
          {"dds", set.dds},
          {"yaml_dir", set.yaml_dir.string()},
          {"bin_dir", bin_dir.string()}};
}

// The keys of --set: they win over `vars` and over robots.slots, as the command line has the last word.
std::set<std::string> commandLineKeys(const Overrides& overrides) {
  std::set<std::string> keys;
  for (const auto& kv : overrides.sets) keys.insert(kv.substr(0, kv.find('=')));
  return keys;
}

// What a shared node cannot use, and why: the per-robot built-ins and the slot entries `vars` lacks.
UnknownHints robotOnlyNames(const NodeSet& set) {
  UnknownHints hints;
  for (const auto& name : robotBuiltins()) hints[name] = "only per_robot nodes have it";
  for (const auto& slot : set.robots.slots) {
    for (const auto& [name, value] : slot) {
      if (!set.vars.count(name)) hints[name] = "it is a robots.slots entry, which only per_robot nodes have";
    }
  }
  return hints;
}

bool isReserved(const std::string& name, const Variables& builtins) {
  const auto& robot = robotBuiltins();
  return builtins.count(name) || std::find(robot.begin(), robot.end(), name) != robot.end();
}

// The built-ins plus `vars`, each substituted once with the built-ins. With `robot_only` (shared nodes), a
// var that uses a name only per_robot nodes have is left out, and the reason added to robot_only, so that
// only a shared node actually using it fails.
Expected<Variables> expandVars(const NodeSet& set, const Variables& builtins, UnknownHints* robot_only) {
  const UnknownHints reasons = robot_only ? *robot_only : UnknownHints{};
  Variables vars = builtins;
  for (const auto& [name, value] : set.vars) {
    if (isReserved(name, builtins))
      return Expected<Variables>::failure("'vars' may not redefine built-in ${" + name + "}");
    const auto refs = referencedNames(value);
    const auto robot_ref = std::find_if(refs.begin(), refs.end(),
                                        [&](const std::string& ref) { return reasons.count(ref) > 0; });
    if (robot_ref != refs.end()) {
      (*robot_only)[name] = "vars." + name + " uses ${" + *robot_ref + "}, which only per_robot nodes have";
      continue;
    }
    auto expanded = substitute(value, builtins);
    if (!expanded.ok()) return Expected<Variables>::failure("vars." + name + ": " + expanded.error());
    vars[name] = std::move(expanded).value();
  }
  return vars;
}

std::string checkSlotNames(const NodeSet& set, const Variables& builtins) {
  for (std::size_t i = 0; i < set.robots.slots.size(); ++i) {
    for (const auto& [name, value] : set.robots.slots[i]) {
      if (isReserved(name, builtins)) {
        return "robots.slots[" + std::to_string(i) + "] may not redefine built-in ${" + name + "}";
      }
    }
  }
  return "";
}

// What robot k's nodes see: the built-ins with its ${namespace}, ${robot} and ${robot_index}, then `vars`
// (which may use those), then its slot entries, except where --set has the last word.
Expected<Variables> robotVariables(const NodeSet& set, const Variables& builtins, const Robot& robot,
                                   const std::set<std::string>& command_line_keys) {
  Variables robot_builtins = builtins;
  robot_builtins["namespace"] = robot.joined_ns;
  robot_builtins["robot"] = robot.ns;
  robot_builtins["robot_index"] = std::to_string(robot.index);
  auto vars = expandVars(set, robot_builtins, nullptr);
  if (!vars.ok())
    return Expected<Variables>::failure("robot " + std::to_string(robot.index) + ": " + vars.error());
  for (const auto& [name, value] : robot.slot) {
    if (!command_line_keys.count(name)) vars.value()[name] = value;
  }
  return vars;
}

// For robots.slots values and robots.namespace: the names that make a robot's namespace are not there yet.
UnknownHints robotDefinitionHints(UnknownHints hints) {
  for (const char* name : {"namespace", "robot"}) {
    hints[name] = "robots.slots and robots.namespace cannot use it: they define the robot's namespace";
  }
  return hints;
}

// Fills one node's argv and env; throws nothing, reports the first problem.
std::string planNode(const NodeSpec& spec, const NodeSet& set, Variables vars, const UnknownHints& hints,
                     const std::string& ns, const fs::path& bin_dir, PlannedNode& node) {
  node.name = spec.name;
  node.ns = ns;
  node.dds = spec.dds.value_or(set.dds);
  vars["dds"] = node.dds;
  vars["node"] = spec.name;
  const std::string ctx = "node '" + spec.name + "': ";
  auto exec = substitute(spec.exec, vars, hints);
  if (!exec.ok()) return ctx + "exec: " + exec.error();
  auto path = findExecutable(exec.value(), bin_dir, set.yaml_dir);
  if (!path.ok()) return ctx + path.error();
  node.exec_path = path.value();
  node.argv = {node.exec_path.string()};
  for (const auto& arg : spec.args) {
    auto value = substitute(arg, vars, hints);
    if (!value.ok()) return ctx + "args: " + value.error();
    node.argv.push_back(value.value());
  }
  if (spec.transport_args) {
    node.argv.insert(node.argv.end(),
                     {"--dds", node.dds, "--domain", std::to_string(set.domain), "--namespace", ns});
    if (!set.secure.empty()) node.argv.insert(node.argv.end(), {"--secure", set.secure});
  }
  node.env = {{"DTRRT_DDS", node.dds}, {"DTRRT_DOMAIN", std::to_string(set.domain)}, {"DTRRT_NAMESPACE", ns}};
  if (!set.secure.empty()) node.env["DTRRT_SECURE"] = set.secure;
  for (const auto& [key, raw] : spec.env) {
    auto value = substitute(raw, vars, hints);
    if (!value.ok()) return ctx + "env." + key + ": " + value.error();
    node.env[key] = value.value();
  }
  return "";
}

std::string planReadiness(const NodeSpec& spec, PlannedNode& node) {
  node.ready_pattern = spec.ready.value_or("");
  try {
    node.ready = std::regex(node.ready_pattern, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    return "node '" + spec.name + "': 'ready' is not a valid regex (" + e.what() + "): " + node.ready_pattern;
  }
  node.ready_timeout_s = spec.ready_timeout_s;
  node.required = spec.required;
  node.exit_with = spec.exit_with;
  node.stop_signal = spec.stop_signal;
  return "";
}

// The security directory after --secure and ${...}: a relative one in the file is the file's, one on the
// command line the caller's (so the nodes, whatever their working directory, get an absolute path).
Expected<std::string> securePath(const NodeSet& set, const Overrides& overrides, const Variables& vars) {
  if (overrides.secure) return overrides.secure->empty() ? "" : fs::absolute(*overrides.secure).string();
  if (set.secure.empty()) return std::string();
  auto value = substitute(set.secure, vars);
  if (!value.ok()) return Expected<std::string>::failure("secure: " + value.error());
  const fs::path path(value.value());
  return (path.is_absolute() ? path : set.yaml_dir / path).lexically_normal().string();
}

// Fast DDS 2.9.1 and Cyclone DDS 0.10.2 fail each other's DDS Security key agreement in one direction
// (SECURITY.md), so a secure node set on two vendors would start and then, depending on GUIDs, leave pairs of
// nodes unmatched: refused here with the nodes of each vendor named.
std::string checkOneVendor(const std::vector<NodeInstance>& instances,
                           const std::vector<PlannedNode>& nodes) {
  std::map<std::string, std::string> byVendor;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!instances[i].spec.transport_args) continue;  // not a DDS node of ours
    auto& names = byVendor[nodes[i].dds];
    names += (names.empty() ? "" : ", ") + nodes[i].name;
  }
  if (byVendor.size() < 2) return "";
  std::string which;
  for (const auto& [vendor, names] : byVendor) which += (which.empty() ? "" : "; ") + vendor + ": " + names;
  return "a secure node set must use one DDS vendor (" + which +
         "): Fast DDS 2.9.1 and Cyclone DDS 0.10.2 fail each other's DDS Security handshake depending on "
         "which side starts it (SECURITY.md). Give every node the same 'dds'.";
}

// The robots, and the variables each robot's nodes see.
struct Fleet {
  std::vector<Robot> robots;
  std::vector<Variables> vars;  // robots[k-1]'s
};

Expected<Fleet> makeFleet(const NodeSet& set, const Overrides& overrides, const Variables& builtins,
                          const Variables& shared_vars, const UnknownHints& robot_only) {
  auto count = robotCount(set.robots, overrides.robots);
  if (!count.ok()) return Expected<Fleet>::failure(count.error());
  Variables file_vars = shared_vars;
  file_vars.erase("namespace");
  auto robots = makeRobots(set.robots, count.value(), set.ns, file_vars, robotDefinitionHints(robot_only));
  if (!robots.ok()) return Expected<Fleet>::failure(robots.error());
  Fleet fleet{std::move(robots).value(), {}};
  const auto command_line_keys = commandLineKeys(overrides);
  for (const auto& robot : fleet.robots) {
    auto vars = robotVariables(set, builtins, robot, command_line_keys);
    if (!vars.ok()) return Expected<Fleet>::failure(vars.error());
    fleet.vars.push_back(std::move(vars).value());
  }
  return fleet;
}

}  // namespace

Expected<fs::path> findExecutable(const std::string& exec, const fs::path& bin_dir,
                                  const fs::path& yaml_dir) {
  if (exec.empty()) return Expected<fs::path>::failure("'exec' is empty");
  const fs::path as_written(exec);
  if (as_written.is_absolute()) {
    if (isExecutableFile(as_written)) return as_written;
    return Expected<fs::path>::failure("executable '" + exec + "' not found or not executable");
  }
  std::vector<fs::path> candidates{bin_dir / as_written};
  if (exec.find('/') == std::string::npos) {
    for (const auto& dir : pathDirs()) candidates.push_back(dir / as_written);
  }
  candidates.push_back(yaml_dir / as_written);
  for (const auto& candidate : candidates) {
    if (isExecutableFile(candidate)) return fs::absolute(candidate).lexically_normal();
  }
  return Expected<fs::path>::failure("executable '" + exec + "' not found in " + bin_dir.string() +
                                     (exec.find('/') == std::string::npos ? ", on PATH" : "") + " or in " +
                                     yaml_dir.string());
}

fs::path ownBinDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

Expected<LaunchPlan> makePlan(const NodeSet& file_set, const Overrides& overrides, const fs::path& bin_dir) {
  NodeSet copy = file_set;
  copy.warnings.clear();  // the caller has the file's warnings already; the plan adds only its own
  auto applied = applyOverrides(std::move(copy), overrides);
  if (!applied.ok()) return Expected<LaunchPlan>::failure(applied.error());
  NodeSet& set = applied.value();
  const Variables builtins = builtinVariables(set, bin_dir);
  if (auto bad = checkSlotNames(set, builtins); !bad.empty()) return Expected<LaunchPlan>::failure(bad);
  UnknownHints robot_only = robotOnlyNames(set);
  auto shared_vars = expandVars(set, builtins, &robot_only);
  if (!shared_vars.ok()) return Expected<LaunchPlan>::failure(shared_vars.error());
  LaunchPlan plan;
  plan.domain = set.domain;
  plan.ns = set.ns;
  plan.grace_period_s = set.grace_period_s;
  plan.warnings = set.warnings;
  auto secure = securePath(set, overrides, shared_vars.value());
  if (!secure.ok()) return Expected<LaunchPlan>::failure(secure.error());
  set.secure = plan.secure = secure.value();
  auto fleet = makeFleet(set, overrides, builtins, shared_vars.value(), robot_only);
  if (!fleet.ok()) return Expected<LaunchPlan>::failure(fleet.error());
  for (const auto& robot : fleet.value().robots) plan.robot_namespaces.push_back(robot.joined_ns);
  auto instances = instantiateNodes(set.nodes, static_cast<int>(fleet.value().robots.size()));
  if (!instances.ok()) return Expected<LaunchPlan>::failure(instances.error());
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < instances.value().size(); ++i) index[instances.value()[i].spec.name] = i;
  for (const auto& instance : instances.value()) {
    const NodeSpec& spec = instance.spec;
    const bool per_robot = instance.robot > 0;
    const Variables& vars = per_robot ? fleet.value().vars[instance.robot - 1] : shared_vars.value();
    const std::string& ns = per_robot ? fleet.value().robots[instance.robot - 1].joined_ns : set.ns;
    PlannedNode node;
    std::string error = planNode(spec, set, vars, per_robot ? UnknownHints{} : robot_only, ns, bin_dir, node);
    if (error.empty()) error = planReadiness(spec, node);
    if (!error.empty()) return Expected<LaunchPlan>::failure(error);
    for (const auto& dep : spec.after) node.after.push_back(index.at(dep));
    node.robot = instance.robot;
    if (per_robot && spec.exit_with) node.exit_group = instance.origin;
    plan.nodes.push_back(std::move(node));
  }
  if (!plan.secure.empty()) {
    if (auto mixed = checkOneVendor(instances.value(), plan.nodes); !mixed.empty()) {
      return Expected<LaunchPlan>::failure(mixed);
    }
  }
  return plan;
}

}  // namespace dtrrt::launch
