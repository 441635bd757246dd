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
