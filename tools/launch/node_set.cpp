#include "node_set.hpp"

#include <yaml-cpp/yaml.h>

#include <csignal>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace dtrrt::launch {
namespace {

// Thrown inside this file only; loadNodeSet turns it into a Result.
struct SpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string where(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return "";
  return "line " + std::to_string(mark.line + 1) + ": ";
}

[[noreturn]] void fail(const YAML::Node& node, const std::string& what) {
  throw SpecError(where(node) + what);
}

template <class T>
T as(const YAML::Node& node, const std::string& key, const char* type_name) {
  if (!node.IsScalar()) fail(node, "'" + key + "' must be " + type_name);
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(node, "'" + key + "' must be " + type_name + ", got '" + node.Scalar() + "'");
  }
}

std::vector<std::string> asStringList(const YAML::Node& node, const std::string& key) {
  if (node.IsScalar()) return {node.Scalar()};  // a single item may be written without brackets
  if (!node.IsSequence()) fail(node, "'" + key + "' must be a list of strings");
  std::vector<std::string> items;
  for (const auto& item : node) items.push_back(as<std::string>(item, key + " item", "a string"));
  return items;
}

std::map<std::string, std::string> asStringMap(const YAML::Node& node, const std::string& key) {
  if (node.IsNull()) return {};
  if (!node.IsMap()) fail(node, "'" + key + "' must be a map of strings");
  std::map<std::string, std::string> map;
  for (const auto& kv : node) {
    map[kv.first.Scalar()] = as<std::string>(kv.second, key + "." + kv.first.Scalar(), "a string");
  }
  return map;
}

void warnUnknownKeys(const YAML::Node& map, const std::set<std::string>& known, const std::string& context,
                     std::vector<std::string>& warnings) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (!known.count(key)) warnings.push_back(where(kv.first) + "unknown key '" + key + "' in " + context);
  }
}

std::string checkVendor(const YAML::Node& node, const std::string& key) {
  auto dds = as<std::string>(node, key, "a string");
  if (!isKnownVendor(dds)) fail(node, "'" + key + "' must be fastdds or cyclonedds, got '" + dds + "'");
  return dds;
}

int parseStopSignal(const YAML::Node& node) {
  const auto text = as<std::string>(node, "stop_signal", "a string");
  if (text == "SIGINT" || text == "INT") return SIGINT;
  if (text == "SIGTERM" || text == "TERM") return SIGTERM;
  fail(node, "'stop_signal' must be SIGINT or SIGTERM, got '" + text + "'");
}

double nonNegative(const YAML::Node& node, const std::string& key) {
  const auto value = as<double>(node, key, "a number");
  if (!(value >= 0.0)) fail(node, "'" + key + "' must be >= 0");
  return value;
}

NodeSpec parseNode(const YAML::Node& node, std::vector<std::string>& warnings) {
  if (!node.IsMap()) fail(node, "each entry of 'nodes' must be a map");
  if (!node["name"]) fail(node, "a node has no 'name'");
  NodeSpec spec;
  spec.name = as<std::string>(node["name"], "name", "a string");
  if (spec.name.empty() || spec.name.find_first_of(" \t/[]") != std::string::npos) {
    fail(node["name"], "node name '" + spec.name + "' must be non-empty, without spaces, '/' or brackets");
  }
  const std::string ctx = "node '" + spec.name + "'";
  if (!node["exec"]) fail(node, ctx + " has no 'exec'");
  spec.exec = as<std::string>(node["exec"], "exec", "a string");
  if (node["args"]) spec.args = asStringList(node["args"], "args");
  if (node["dds"]) spec.dds = checkVendor(node["dds"], "dds");
  if (node["env"]) spec.env = asStringMap(node["env"], "env");
  if (node["ready"]) spec.ready = as<std::string>(node["ready"], "ready", "a string (a regex)");
  if (node["ready_timeout_s"]) spec.ready_timeout_s = nonNegative(node["ready_timeout_s"], "ready_timeout_s");
  if (node["after"]) spec.after = asStringList(node["after"], "after");
  if (node["required"]) spec.required = as<bool>(node["required"], "required", "true or false");
  if (node["exit_with"]) spec.exit_with = as<bool>(node["exit_with"], "exit_with", "true or false");
  if (node["transport_args"]) {
    spec.transport_args = as<bool>(node["transport_args"], "transport_args", "true or false");
  }
  if (node["stop_signal"]) spec.stop_signal = parseStopSignal(node["stop_signal"]);
  if (node["per_robot"]) spec.per_robot = as<bool>(node["per_robot"], "per_robot", "true or false");
  static const std::set<std::string> known{"name",
                                           "exec",
                                           "args",
                                           "dds",
                                           "env",
                                           "ready",
                                           "ready_timeout_s",
                                           "after",
                                           "required",
                                           "exit_with",
                                           "transport_args",
                                           "stop_signal",
                                           "per_robot"};
  warnUnknownKeys(node, known, ctx, warnings);
  return spec;
}

RobotsSpec parseRobots(const YAML::Node& node, std::vector<std::string>& warnings) {
  if (!node.IsMap()) fail(node, "'robots' must be a map with 'count', 'namespace' and/or 'slots'");
  RobotsSpec robots;
  if (node["count"]) {
    robots.count = as<int>(node["count"], "robots.count", "an integer");
    if (*robots.count < 0 || *robots.count > kMaxRobots) {
      fail(node["count"], "'robots.count' must be 0.." + std::to_string(kMaxRobots) + ", got " +
                              std::to_string(*robots.count));
    }
  }
  if (node["namespace"])
    robots.ns_pattern = as<std::string>(node["namespace"], "robots.namespace", "a string");
  if (const YAML::Node slots = node["slots"]) {
    if (!slots.IsSequence()) fail(slots, "'robots.slots' must be a list of maps, one per robot");
    for (std::size_t i = 0; i < slots.size(); ++i) {
      robots.slots.push_back(asStringMap(slots[i], "robots.slots[" + std::to_string(i) + "]"));
    }
  }
  warnUnknownKeys(node, {"count", "namespace", "slots"}, "'robots'", warnings);
  return robots;
}

void checkNames(const std::vector<NodeSpec>& nodes) {
  std::set<std::string> names;
  for (const auto& node : nodes) {
    if (!names.insert(node.name).second) throw SpecError("duplicate node name '" + node.name + "'");
  }
  for (const auto& node : nodes) {
    for (const auto& dep : node.after) {
      if (!names.count(dep)) {
        throw SpecError("node '" + node.name + "' is 'after' unknown node '" + dep + "'");
      }
    }
  }
  const std::string cycle = findCycle(nodes);
  if (!cycle.empty()) throw SpecError("cycle in 'after': " + cycle);
}

NodeSet parseRoot(const YAML::Node& root, const std::filesystem::path& yaml_dir) {
  if (!root.IsMap()) throw SpecError("the node set must be a YAML map with a 'nodes' list");
  NodeSet set;
  set.yaml_dir = yaml_dir;
  if (root["domain"]) set.domain = as<int>(root["domain"], "domain", "an integer");
  if (root["namespace"]) set.ns = as<std::string>(root["namespace"], "namespace", "a string");
  if (root["dds"]) set.dds = checkVendor(root["dds"], "dds");
  if (root["grace_period_s"]) set.grace_period_s = nonNegative(root["grace_period_s"], "grace_period_s");
  if (root["vars"]) set.vars = asStringMap(root["vars"], "vars");
  if (root["secure"]) set.secure = as<std::string>(root["secure"], "secure", "a string (a directory)");
  if (root["robots"]) set.robots = parseRobots(root["robots"], set.warnings);
  const YAML::Node nodes = root["nodes"];
  if (!nodes || !nodes.IsSequence() || nodes.size() == 0) {
    throw SpecError("the node set needs a non-empty 'nodes' list");
  }
  for (const auto& node : nodes) set.nodes.push_back(parseNode(node, set.warnings));
  warnUnknownKeys(root, {"domain", "namespace", "dds", "grace_period_s", "vars", "secure", "robots", "nodes"},
                  "the node set", set.warnings);
  checkNames(set.nodes);
  return set;
}

std::string lineOf(const std::string& text, int line) {
  std::istringstream in(text);
  std::string current;
  for (int i = 0; i <= line && std::getline(in, current); ++i) {
  }
  return current;
}

// In a flow list or map, '{' opens a map: an unquoted ${var} there is the usual cause of a parse error.
std::string describeYamlError(const YAML::Exception& e, const std::string& text) {
  std::ostringstream msg;
  msg << "malformed YAML";
  if (e.mark.line >= 0) msg << " at line " << e.mark.line + 1 << ", column " << e.mark.column + 1;
  msg << ": " << e.msg;
  if (e.mark.line >= 0 && lineOf(text, e.mark.line).find("${") != std::string::npos) {
    msg << " (inside [ ] or { }, a value with ${...} must be quoted: \"${yaml_dir}/x\")";
  }
  return msg.str();
}

}  // namespace

bool isKnownVendor(const std::string& dds) {
  return dds == "fastdds" || dds == "cyclonedds";
}

std::string findCycle(const std::vector<NodeSpec>& nodes) {
  std::map<std::string, const NodeSpec*> by_name;
  for (const auto& node : nodes) by_name[node.name] = &node;
  enum class Mark { kNew, kOnPath, kDone };
  std::map<std::string, Mark> mark;
  std::vector<std::string> path;
  std::function<std::string(const std::string&)> visit = [&](const std::string& name) -> std::string {
    mark[name] = Mark::kOnPath;
    path.push_back(name);
    auto it = by_name.find(name);
    for (const auto& dep : it == by_name.end() ? std::vector<std::string>{} : it->second->after) {
      if (mark[dep] == Mark::kOnPath) {
        std::string cycle;
        for (auto p = std::find(path.begin(), path.end(), dep); p != path.end(); ++p) cycle += *p + " -> ";
        return cycle + dep;
      }
      if (mark[dep] == Mark::kNew) {
        if (auto cycle = visit(dep); !cycle.empty()) return cycle;
      }
    }
    path.pop_back();
    mark[name] = Mark::kDone;
    return "";
  };
  for (const auto& node : nodes) {
    if (mark[node.name] == Mark::kNew) {
      if (auto cycle = visit(node.name); !cycle.empty()) return cycle;
    }
  }
  return "";
}

Expected<NodeSet> parseNodeSet(const std::string& text, const std::filesystem::path& yaml_dir) {
  try {
    return parseRoot(YAML::Load(text), yaml_dir);
  } catch (const YAML::Exception& e) {
    return Expected<NodeSet>::failure(describeYamlError(e, text));
  } catch (const SpecError& e) {
    return Expected<NodeSet>::failure(e.what());
  }
}

Expected<NodeSet> loadNodeSet(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return Expected<NodeSet>::failure("node-set file '" + file.string() +
                                      "' does not exist or is not a file");
  }
  std::ifstream in(file);
  if (!in) return Expected<NodeSet>::failure("cannot read node-set file '" + file.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  auto set = parseNodeSet(text.str(), std::filesystem::absolute(file).parent_path());
  if (!set.ok()) return Expected<NodeSet>::failure(file.string() + ": " + set.error());
  return set;
}

}  // namespace dtrrt::launch
