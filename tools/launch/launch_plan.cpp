#include "launch_plan.hpp"

#include <unistd.h>

#include <cstdlib>
#include <sstream>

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
    if (!set.vars.count(key)) set.warnings.push_back("--set " + key + ": not declared under 'vars:'");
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

// The variables every string of the file may use: the built-ins, then `vars` (each substituted once).
Expected<Variables> globalVariables(const NodeSet& set, const fs::path& bin_dir) {
  const Variables builtins = builtinVariables(set, bin_dir);
  Variables vars = builtins;
  for (const auto& [name, value] : set.vars) {
    if (builtins.count(name))
      return Expected<Variables>::failure("'vars' may not redefine built-in ${" + name + "}");
    auto expanded = substitute(value, builtins);
    if (!expanded.ok()) return Expected<Variables>::failure("vars." + name + ": " + expanded.error());
    vars[name] = std::move(expanded).value();
  }
  return vars;
}

// Fills one node's argv and env; throws nothing, reports the first problem.
std::string planNode(const NodeSpec& spec, const NodeSet& set, Variables vars, const fs::path& bin_dir,
                     PlannedNode& node) {
  node.name = spec.name;
  node.dds = spec.dds.value_or(set.dds);
  vars["dds"] = node.dds;
  vars["node"] = spec.name;
  const std::string ctx = "node '" + spec.name + "': ";
  auto exec = substitute(spec.exec, vars);
  if (!exec.ok()) return ctx + "exec: " + exec.error();
  auto path = findExecutable(exec.value(), bin_dir, set.yaml_dir);
  if (!path.ok()) return ctx + path.error();
  node.exec_path = path.value();
  node.argv = {node.exec_path.string()};
  for (const auto& arg : spec.args) {
    auto value = substitute(arg, vars);
    if (!value.ok()) return ctx + "args: " + value.error();
    node.argv.push_back(value.value());
  }
  if (spec.transport_args) {
    node.argv.insert(node.argv.end(),
                     {"--dds", node.dds, "--domain", std::to_string(set.domain), "--namespace", set.ns});
    if (!set.secure.empty()) node.argv.insert(node.argv.end(), {"--secure", set.secure});
  }
  node.env = {
      {"DTRRT_DDS", node.dds}, {"DTRRT_DOMAIN", std::to_string(set.domain)}, {"DTRRT_NAMESPACE", set.ns}};
  if (!set.secure.empty()) node.env["DTRRT_SECURE"] = set.secure;
  for (const auto& [key, raw] : spec.env) {
    auto value = substitute(raw, vars);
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
std::string checkOneVendor(const NodeSet& set, const std::vector<PlannedNode>& nodes) {
  std::map<std::string, std::string> byVendor;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!set.nodes[i].transport_args) continue;  // not a DDS node of ours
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
  auto set = applyOverrides(std::move(copy), overrides);
  if (!set.ok()) return Expected<LaunchPlan>::failure(set.error());
  auto vars = globalVariables(set.value(), bin_dir);
  if (!vars.ok()) return Expected<LaunchPlan>::failure(vars.error());
  LaunchPlan plan;
  plan.domain = set.value().domain;
  plan.ns = set.value().ns;
  plan.grace_period_s = set.value().grace_period_s;
  plan.warnings = set.value().warnings;
  auto secure = securePath(set.value(), overrides, vars.value());
  if (!secure.ok()) return Expected<LaunchPlan>::failure(secure.error());
  set.value().secure = plan.secure = secure.value();
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < set.value().nodes.size(); ++i) index[set.value().nodes[i].name] = i;
  for (const auto& spec : set.value().nodes) {
    PlannedNode node;
    std::string error = planNode(spec, set.value(), vars.value(), bin_dir, node);
    if (error.empty()) error = planReadiness(spec, node);
    if (!error.empty()) return Expected<LaunchPlan>::failure(error);
    for (const auto& dep : spec.after) node.after.push_back(index.at(dep));
    plan.nodes.push_back(std::move(node));
  }
  if (!plan.secure.empty()) {
    if (auto mixed = checkOneVendor(set.value(), plan.nodes); !mixed.empty()) {
      return Expected<LaunchPlan>::failure(mixed);
    }
  }
  return plan;
}

}  // namespace dtrrt::launch
