// The launcher's pure parts: node-set parsing and checks, substitution, planning, line splitting.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "launch_plan.hpp"
#include "node_set.hpp"
#include "output.hpp"
#include "substitute.hpp"

namespace dtrrt::launch {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(Substitute, ReplacesKnownNamesAndKeepsOtherDollars) {
  const Variables vars{{"a", "1"}, {"name", "planner"}};
  auto out = substitute("x${a}y-${name}-$HOME-$${a}-$", vars);
  ASSERT_TRUE(out.ok()) << out.error();
  EXPECT_EQ(out.value(), "x1y-planner-$HOME-${a}-$");
}

TEST(Substitute, ListsReferencedNames) {
  EXPECT_THAT(referencedNames("a${x}b$${y}${z}$w ${open"), ElementsAre("x", "z"));
}

TEST(Substitute, RejectsUnknownAndUnclosed) {
  EXPECT_THAT(substitute("${missing}", {}).error(), HasSubstr("unknown variable '${missing}'"));
  EXPECT_THAT(substitute("abc ${open", {{"open", "x"}}).error(), HasSubstr("unclosed"));
}

std::string twoNodes(const std::string& a_extra, const std::string& b_extra) {
  return "nodes:\n  - name: a\n    exec: /bin/true\n" + a_extra + "  - name: b\n    exec: /bin/true\n" +
         b_extra;
}

TEST(NodeSetParse, ReadsEveryField) {
  auto set =
      parseNodeSet("domain: 7\nnamespace: r1\ndds: cyclonedds\ngrace_period_s: 0.5\nvars: {x: '1'}\n" +
                       twoNodes("    args: [p, q]\n    env: {K: V}\n    ready: 'up'\n    ready_timeout_s: 2\n"
                                "    required: false\n    transport_args: false\n    stop_signal: SIGTERM\n",
                                "    dds: fastdds\n    after: a\n    exit_with: true\n"),
                   "/tmp");
  ASSERT_TRUE(set.ok()) << set.error();
  const auto& s = set.value();
  EXPECT_EQ(s.domain, 7);
  EXPECT_EQ(s.ns, "r1");
  EXPECT_EQ(s.dds, "cyclonedds");
  EXPECT_DOUBLE_EQ(s.grace_period_s, 0.5);
  ASSERT_EQ(s.nodes.size(), 2u);
  EXPECT_THAT(s.nodes[0].args, ElementsAre("p", "q"));
  EXPECT_EQ(s.nodes[0].env.at("K"), "V");
  EXPECT_EQ(s.nodes[0].ready.value_or(""), "up");
  EXPECT_FALSE(s.nodes[0].required);
  EXPECT_FALSE(s.nodes[0].transport_args);
  EXPECT_EQ(s.nodes[0].stop_signal, 15);
  EXPECT_EQ(s.nodes[1].dds.value_or(""), "fastdds");
  EXPECT_THAT(s.nodes[1].after, ElementsAre("a"));
  EXPECT_TRUE(s.nodes[1].exit_with);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(NodeSetParse, HintsAtQuotingForAnUnquotedVariableInAFlowList) {
  auto set = parseNodeSet("nodes:\n  - name: a\n    exec: x\n    args: [--map, ${yaml_dir}/m.yaml]\n", "/");
  ASSERT_FALSE(set.ok());
  EXPECT_THAT(set.error(), HasSubstr("malformed YAML at line 4"));
  EXPECT_THAT(set.error(), HasSubstr("must be quoted"));
  auto quoted =
      parseNodeSet("nodes:\n  - name: a\n    exec: x\n    args: [--map, \"${yaml_dir}/m.yaml\"]\n", "/");
  ASSERT_TRUE(quoted.ok()) << quoted.error();
  EXPECT_EQ(quoted.value().nodes[0].args[1], "${yaml_dir}/m.yaml");
}

TEST(NodeSetParse, FindsCyclesThroughLongerChains) {
  auto set = parseNodeSet(
      "nodes:\n"
      "  - {name: a, exec: x, after: [c]}\n  - {name: b, exec: x, after: [a]}\n"
      "  - {name: c, exec: x, after: [b]}\n  - {name: d, exec: x}\n",
      "/tmp");
  ASSERT_FALSE(set.ok());
  EXPECT_THAT(set.error(), HasSubstr("cycle in 'after': a -> c -> b -> a"));
  EXPECT_THAT(parseNodeSet("nodes:\n  - {name: a, exec: x, after: [a]}\n", "/").error(), HasSubstr("a -> a"));
}

TEST(NodeSetParse, AcceptsADiamond) {
  auto set = parseNodeSet(
      "nodes:\n  - {name: a, exec: x}\n  - {name: b, exec: x, after: [a]}\n"
      "  - {name: c, exec: x, after: [a]}\n  - {name: d, exec: x, after: [b, c]}\n",
      "/tmp");
  EXPECT_TRUE(set.ok()) << set.error();
}

TEST(NodeSetParse, WarnsAboutUnknownKeysWithTheirLine) {
  auto set = parseNodeSet("domian: 3\n" + twoNodes("    requird: true\n", ""), "/tmp");
  ASSERT_TRUE(set.ok()) << set.error();
  EXPECT_THAT(set.value().warnings, ElementsAre("line 5: unknown key 'requird' in node 'a'",
                                                "line 1: unknown key 'domian' in the node set"));
}

TEST(NodeSetParse, RejectsBadNames) {
  EXPECT_THAT(parseNodeSet("nodes:\n  - {name: 'a b', exec: x}\n", "/").error(), HasSubstr("without spaces"));
  EXPECT_THAT(parseNodeSet("nodes:\n  - {exec: x}\n", "/").error(), HasSubstr("has no 'name'"));
  EXPECT_THAT(parseNodeSet("nodes:\n  - {name: a}\n", "/").error(), HasSubstr("node 'a' has no 'exec'"));
}

TEST(NodeSetLoad, NamesTheMissingFile) {
  auto set = loadNodeSet("/nonexistent/set.yaml");
  ASSERT_FALSE(set.ok());
  EXPECT_THAT(set.error(), HasSubstr("'/nonexistent/set.yaml' does not exist"));
}

NodeSet parsed(const std::string& text) {
  auto set = parseNodeSet(text, "/tmp");
  EXPECT_TRUE(set.ok()) << set.error();
  return set.value();
}

TEST(MakePlan, AppendsTransportArgumentsAndEnvironment) {
  const auto set =
      parsed("domain: 9\nnamespace: n\n" +
             twoNodes("    args: ['${dds}:${node}']\n", "    dds: cyclonedds\n    transport_args: false\n"));
  Overrides overrides;
  overrides.dds = "cyclonedds";
  auto plan = makePlan(set, overrides, "/usr/bin");
  ASSERT_TRUE(plan.ok()) << plan.error();
  const auto& a = plan.value().nodes[0];
  EXPECT_THAT(a.argv, ElementsAre("/bin/true", "cyclonedds:a", "--dds", "cyclonedds", "--domain", "9",
                                  "--namespace", "n"));
  EXPECT_EQ(a.env.at("DTRRT_DDS"), "cyclonedds");
  EXPECT_EQ(a.env.at("DTRRT_DOMAIN"), "9");
  EXPECT_EQ(a.env.at("DTRRT_NAMESPACE"), "n");
  EXPECT_THAT(plan.value().nodes[1].argv, ElementsAre("/bin/true"));
}

TEST(MakePlan, SetOverridesVarsAndWarnsAboutUndeclared) {
  const auto set =
      parsed("vars: {x: 'file'}\nnodes:\n  - {name: a, exec: /bin/true, args: ['${x}', '${y}']}\n");
  Overrides overrides;
  overrides.sets = {"x=flag", "y=new"};
  auto plan = makePlan(set, overrides, "/usr/bin");
  ASSERT_TRUE(plan.ok()) << plan.error();
  EXPECT_EQ(plan.value().nodes[0].argv[1], "flag");
  EXPECT_EQ(plan.value().nodes[0].argv[2], "new");
  EXPECT_THAT(plan.value().warnings, ElementsAre(HasSubstr("--set y")));
  overrides.sets = {"novalue"};
  EXPECT_THAT(makePlan(set, overrides, "/usr/bin").error(), HasSubstr("key=value"));
}

TEST(MakePlan, RejectsRedefiningABuiltIn) {
  const auto set = parsed("vars: {domain: '3'}\nnodes:\n  - {name: a, exec: /bin/true}\n");
  EXPECT_THAT(makePlan(set, {}, "/usr/bin").error(), HasSubstr("built-in ${domain}"));
}

// A fleet file: a shared mapping node and viewer, per_robot sim and mission; `robots` and `extra` vary.
std::string fleet(const std::string& robots, const std::string& viewer_extra = "",
                  const std::string& head = "") {
  return head + robots +
         "nodes:\n"
         "  - {name: mapping, exec: /bin/true}\n"
         "  - name: sim\n    exec: /bin/true\n    per_robot: true\n    after: [mapping]\n"
         "    args: ['${namespace}|${robot}|${robot_index}|${node}']\n"
         "  - {name: mission, exec: /bin/true, per_robot: true, after: [sim], exit_with: true}\n"
         "  - name: viewer\n    exec: /bin/true\n    after: [mission]\n" +
         viewer_extra;
}

std::vector<std::string> names(const LaunchPlan& plan) {
  std::vector<std::string> out;
  for (const auto& node : plan.nodes) out.push_back(node.name);
  return out;
}

Expected<LaunchPlan> planOf(const std::string& text, const Overrides& overrides = {}) {
  auto set = parseNodeSet(text, "/tmp");
  if (!set.ok()) return Expected<LaunchPlan>::failure(set.error());
  return makePlan(set.value(), overrides, "/usr/bin");
}

TEST(Fleet, PerRobotNodesBecomeOneNamedInstancePerRobot) {
  auto plan = planOf(fleet("robots: {count: 3}\n"));
  ASSERT_TRUE(plan.ok()) << plan.error();
  EXPECT_THAT(names(plan.value()), ElementsAre("mapping", "sim_1", "sim_2", "sim_3", "mission_1", "mission_2",
                                               "mission_3", "viewer"));
  EXPECT_EQ(plan.value().nodes[0].robot, 0);
  EXPECT_EQ(plan.value().nodes[3].robot, 3);
  EXPECT_EQ(plan.value().nodes[4].exit_group, "mission");  // its instances end the run together
  EXPECT_EQ(plan.value().nodes[7].exit_group, "");
}

TEST(Fleet, DefaultCountIsTheNumberOfSlotsOrOne) {
  auto one = planOf(fleet(""));
  ASSERT_TRUE(one.ok()) << one.error();
  EXPECT_THAT(names(one.value()), ElementsAre("mapping", "sim_1", "mission_1", "viewer"));
  auto two = planOf(fleet("robots:\n  slots: [{x: '1'}, {x: '2'}]\n"));
  ASSERT_TRUE(two.ok()) << two.error();
  EXPECT_EQ(two.value().nodes.size(), 6u);
}

TEST(Fleet, GivesEachRobotItsJoinedNamespaceInArgvAndEnvironment) {
  auto plan = planOf(fleet("robots: {count: 2}\n", "    args: ['${namespace}']\n", "namespace: demo\n"));
  ASSERT_TRUE(plan.ok()) << plan.error();
  const auto& sim_2 = plan.value().nodes[2];
  EXPECT_THAT(sim_2.argv, ElementsAre("/bin/true", "demo/robot2|robot2|2|sim_2", "--dds", "fastdds",
                                      "--domain", "0", "--namespace", "demo/robot2"));
  EXPECT_EQ(sim_2.env.at("DTRRT_NAMESPACE"), "demo/robot2");
  EXPECT_EQ(sim_2.ns, "demo/robot2");
  const auto& viewer = plan.value().nodes.back();
  EXPECT_THAT(viewer.argv,
              ElementsAre("/bin/true", "demo", "--dds", "fastdds", "--domain", "0", "--namespace", "demo"));
  EXPECT_EQ(viewer.env.at("DTRRT_NAMESPACE"), "demo");
  EXPECT_THAT(plan.value().robot_namespaces, ElementsAre("demo/robot1", "demo/robot2"));

  auto bare = planOf(fleet("robots: {count: 1}\n"));  // no set namespace: just the robot's
  ASSERT_TRUE(bare.ok()) << bare.error();
  EXPECT_EQ(bare.value().nodes[1].argv[1], "robot1|robot1|1|sim_1");
  EXPECT_EQ(bare.value().nodes[1].argv.back(), "robot1");

  auto named = planOf(fleet("robots:\n  namespace: 'r_${id}'\n  slots: [{id: a}, {id: b}]\n"));
  ASSERT_TRUE(named.ok()) << named.error();
  EXPECT_EQ(named.value().nodes[2].argv[1], "r_b|r_b|2|sim_2");
  EXPECT_THAT(planOf(fleet("robots: {count: 2, namespace: same}\n")).error(),
              HasSubstr("robots 1 and 2 have the same namespace 'same'"));
}

TEST(Fleet, SlotVariablesOverrideVarsForTheirRobotAndSetHasTheLastWord) {
  const std::string text =
      "vars: {start_x: '0'}\nrobots:\n  slots:\n    - {start_x: '2.0', goal: '${robot_index}:9'}\n"
      "    - {start_x: '3.0', goal: '8'}\n"
      "nodes:\n"
      "  - {name: sim, exec: /bin/true, per_robot: true, transport_args: false, args: ['${start_x}', "
      "'${goal}']}\n"
      "  - {name: viewer, exec: /bin/true, transport_args: false, args: ['${start_x}']}\n";
  auto plan = planOf(text);
  ASSERT_TRUE(plan.ok()) << plan.error();
  EXPECT_THAT(plan.value().nodes[0].argv, ElementsAre("/bin/true", "2.0", "1:9"));
  EXPECT_THAT(plan.value().nodes[1].argv, ElementsAre("/bin/true", "3.0", "8"));
  EXPECT_THAT(plan.value().nodes[2].argv, ElementsAre("/bin/true", "0"));  // shared: the vars value
  Overrides overrides;
  overrides.sets = {"start_x=5", "goal=7"};
  auto set = planOf(text, overrides);
  ASSERT_TRUE(set.ok()) << set.error();
  EXPECT_THAT(set.value().nodes[1].argv, ElementsAre("/bin/true", "5", "7"));
  EXPECT_TRUE(set.value().warnings.empty()) << "goal is declared, in robots.slots";
}

TEST(Fleet, RobotsFlagOverridesTheCount) {
  Overrides overrides;
  overrides.robots = 2;
  auto plan = planOf(fleet("robots: {count: 5}\n"), overrides);
  ASSERT_TRUE(plan.ok()) << plan.error();
  EXPECT_THAT(names(plan.value()),
              ElementsAre("mapping", "sim_1", "sim_2", "mission_1", "mission_2", "viewer"));
  overrides.robots = 65;
  EXPECT_THAT(planOf(fleet(""), overrides).error(), HasSubstr("--robots 65 is outside 0..64"));
  EXPECT_THAT(planOf(fleet("robots: {count: 65}\n")).error(), HasSubstr("'robots.count' must be 0..64"));
}

TEST(Fleet, CountAboveTheSlotsIsAnErrorNamingBothNumbers) {
  const std::string slots = "  slots: [{x: '1'}, {x: '2'}]\n";
  EXPECT_THAT(planOf(fleet("robots:\n  count: 3\n" + slots)).error(),
              HasSubstr("robots.count 3 asks for more robots than the 2 entries of robots.slots"));
  Overrides overrides;
  overrides.robots = 4;
  EXPECT_THAT(planOf(fleet("robots:\n" + slots), overrides).error(),
              HasSubstr("--robots 4 asks for more robots than the 2 entries of robots.slots"));
  overrides.robots = 1;  // fewer robots than slots: the first ones
  EXPECT_TRUE(planOf(fleet("robots:\n" + slots), overrides).ok());
}

TEST(Fleet, SharedNodeCannotUseRobotVariables) {
  const std::string robots = "vars: {log: 'log_${robot}'}\nrobots:\n  slots: [{goal: '9'}]\n";
  for (const std::string name : {"robot", "robot_index", "goal", "log"}) {
    auto plan = planOf(fleet(robots, "    args: ['${" + name + "}']\n"));
    ASSERT_FALSE(plan.ok()) << name;
    EXPECT_THAT(plan.error(), HasSubstr("node 'viewer': args: unknown variable '${" + name + "}'"));
    EXPECT_THAT(plan.error(), HasSubstr("only per_robot nodes have"));
  }
  EXPECT_THAT(planOf(fleet("vars: {robot: x}\n")).error(), HasSubstr("may not redefine built-in ${robot}"));
  EXPECT_THAT(planOf(fleet("robots:\n  slots: [{domain: '3'}]\n")).error(),
              HasSubstr("robots.slots[0] may not redefine built-in ${domain}"));
}

TEST(Fleet, AfterMeansTheSameRobotsInstanceOrEveryInstance) {
  auto plan = planOf(fleet("robots: {count: 2}\n"));
  ASSERT_TRUE(plan.ok()) << plan.error();
  const auto& nodes = plan.value().nodes;        // mapping sim_1 sim_2 mission_1 mission_2 viewer
  EXPECT_THAT(nodes[1].after, ElementsAre(0u));  // per_robot after shared: the shared one
  EXPECT_THAT(nodes[2].after, ElementsAre(0u));
  EXPECT_THAT(nodes[3].after, ElementsAre(1u));      // mission_1 after sim_1
  EXPECT_THAT(nodes[4].after, ElementsAre(2u));      // mission_2 after sim_2
  EXPECT_THAT(nodes[5].after, ElementsAre(3u, 4u));  // shared after per_robot: every instance
}

TEST(Fleet, CycleThroughPerRobotNodesIsFound) {
  auto set = parseNodeSet(
      "nodes:\n  - {name: hub, exec: x, after: [sim]}\n  - {name: sim, exec: x, per_robot: true, after: "
      "[hub]}\n",
      "/tmp");
  ASSERT_FALSE(set.ok());
  EXPECT_THAT(set.error(), HasSubstr("cycle in 'after': hub -> sim -> hub"));
}

TEST(Fleet, CountZeroDropsPerRobotNodesAndAfterEntriesNamingThem) {
  auto plan = planOf(fleet("robots: {count: 0}\n", "    args: ['${namespace}']\n"));
  ASSERT_TRUE(plan.ok()) << plan.error();
  EXPECT_THAT(names(plan.value()), ElementsAre("mapping", "viewer"));
  EXPECT_TRUE(plan.value().nodes[1].after.empty());
  EXPECT_TRUE(plan.value().robot_namespaces.empty());
}

TEST(Fleet, InstanceNamedLikeASharedNodeIsAnError) {
  auto plan = planOf(
      "nodes:\n  - {name: sim, exec: /bin/true, per_robot: true}\n  - {name: sim_2, exec: /bin/true}\n"
      "robots: {count: 2}\n");
  EXPECT_THAT(plan.error(), HasSubstr("robot 2's instance of per_robot node 'sim' would be named 'sim_2'"));
}

TEST(FindExecutable, LooksInBinDirThenPathThenYamlDir) {
  EXPECT_EQ(findExecutable("true", "/bin", "/nowhere").value(), "/bin/true");
  EXPECT_TRUE(findExecutable("sh", "/nowhere", "/nowhere").ok());               // on PATH
  EXPECT_EQ(findExecutable("bin/true", "/nowhere", "/").value(), "/bin/true");  // relative to the YAML
  EXPECT_THAT(findExecutable("./no_such", "/a", "/b").error(), HasSubstr("not found in /a or in /b"));
  EXPECT_FALSE(findExecutable("/etc/passwd", "/", "/").ok());  // exists, not executable
}

TEST(LineSplitter, JoinsPiecesSplitsLinesAndCapsLength) {
  std::vector<std::string> lines;
  const auto collect = [&](std::string_view l) { lines.emplace_back(l); };
  LineSplitter splitter(8);
  splitter.feed("ab", collect);
  splitter.feed("c\nde\r\nf", collect);
  splitter.feed("0123456789", collect);
  splitter.finish(collect);
  EXPECT_THAT(lines, ElementsAre("abc", "de", "f0123456789"));
}

TEST(DisplayCommand, QuotesWhatAShellWouldSplitAndKeepsOneLine) {
  EXPECT_EQ(displayCommand({"/bin/sh", "-c", "echo 'hi' there\nexit 3", "a=b,c"}),
            "/bin/sh -c 'echo '\\''hi'\\'' there\\nexit 3' a=b,c");
  EXPECT_EQ(displayCommand({"x", ""}), "x ''");
}

TEST(Prefix, PadsToTheLongestName) {
  EXPECT_EQ(prefixWidth({"a", "planner_node"}), 12u);
  EXPECT_EQ(prefixWidth({"a"}), 6u);  // "launch"
  EXPECT_EQ(makePrefix("a", 6), "[a     ]");
}

}  // namespace
}  // namespace dtrrt::launch
