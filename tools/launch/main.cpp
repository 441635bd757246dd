// dtrrt_launch: starts a node set from a YAML file and supervises it. See tools/launch/README.md.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>

#include "launch_plan.hpp"
#include "node_set.hpp"
#include "output.hpp"
#include "supervisor.hpp"

namespace {

using namespace dtrrt::launch;

struct Options {
  std::string file;
  Overrides overrides;
  bool dry_run = false;
};

void addOptions(CLI::App& app, Options& options) {
  app.add_option("nodeset", options.file, "node-set YAML file")->required();
  app.add_option("--domain", options.overrides.domain, "DDS domain id for every node (overrides the file)")
      ->check(CLI::Range(0, kMaxDomain));
  app.add_option("--dds", options.overrides.dds, "default DDS vendor (a node's own 'dds' still wins)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--namespace", options.overrides.ns, "topic namespace for every node (overrides the file)");
  app.add_option("--secure", options.overrides.secure,
                 "DDS Security directory (scripts/make_pki.sh) for every DDS node; overrides 'secure'");
  app.add_option("--set", options.overrides.sets, "override a 'vars' entry: key=value (repeatable)")
      ->allow_extra_args(false);  // one key=value per --set, so that a later positional is not taken
  app.add_option("--robots", options.overrides.robots,
                 "number of robots the per_robot nodes are started for (overrides robots.count)")
      ->check(CLI::Range(0, kMaxRobots));
  app.add_option("--grace", options.overrides.grace_period_s,
                 "seconds between the stop signal and SIGKILL (overrides grace_period_s)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--dry-run", options.dry_run, "check the node set, print each node's command and exit");
}

std::vector<std::string> nodeNames(const NodeSet& set) {
  std::vector<std::string> names;
  for (const auto& node : set.nodes) names.push_back(node.name);
  return names;
}

std::vector<std::string> nodeNames(const LaunchPlan& plan) {
  std::vector<std::string> names;
  for (const auto& node : plan.nodes) names.push_back(node.name);
  return names;
}

void printPlan(const LaunchPlan& plan) {
  const bool fleet =
      std::any_of(plan.nodes.begin(), plan.nodes.end(), [](const auto& n) { return n.robot > 0; });
  if (fleet) {
    std::string namespaces;
    for (const auto& ns : plan.robot_namespaces) namespaces += (namespaces.empty() ? "" : ", ") + ns;
    spdlog::info("{} robot(s): {}", plan.robot_namespaces.size(), namespaces);
  }
  for (const auto& node : plan.nodes) {
    const std::string robot = node.robot > 0 ? ", robot " + std::to_string(node.robot) : "";
    spdlog::info("{} ({}{}{}{}, namespace '{}'): {}", node.name, node.dds, robot,
                 node.required ? ", required" : "", node.exit_with ? ", exit_with" : "", node.ns,
                 displayCommand(node.argv));
  }
}

int run(int argc, char** argv) {
  CLI::App app{
      "Starts a node set from a YAML file, prefixes each node's output with its name, waits for the nodes "
      "to be ready, and stops them all on Ctrl-C or when a required node dies."};
  Options options;
  addOptions(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help or the error
    return code == 0 ? 0 : kExitBadConfig;
  }

  setupLauncherLog(prefixWidth({}));
  auto set = loadNodeSet(options.file);
  if (!set.ok()) {
    spdlog::error("{}", set.error());
    return kExitBadConfig;
  }
  setupLauncherLog(prefixWidth(nodeNames(set.value())));
  for (const auto& warning : set.value().warnings) spdlog::warn("{}: {}", options.file, warning);
  auto plan = makePlan(set.value(), options.overrides, ownBinDir());
  if (!plan.ok()) {
    spdlog::error("{}: {}", options.file, plan.error());
    return kExitBadConfig;
  }
  setupLauncherLog(prefixWidth(nodeNames(plan.value())));  // per_robot instances have longer names
  for (const auto& warning : plan.value().warnings) spdlog::warn("{}", warning);
  if (options.dry_run) {
    printPlan(plan.value());
    return 0;
  }
  Supervisor supervisor(plan.value());
  return supervisor.run();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitNodeFailed;
  }
}
