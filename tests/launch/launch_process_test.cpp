// The real dtrrt_launch on node sets of /bin/sh nodes: output, readiness, failure, signals, exit codes,
// errors.
#include <gmock/gmock.h>
#include <signal.h>
#include <unistd.h>

#include <regex>
#include <sstream>

#include "launch_harness.hpp"

namespace dtrrt::launch::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A /bin/sh node without the transport flags; `script` runs with the scratch directory as $D.
std::string shNode(const std::string& name, const std::string& script, const std::string& extra = "") {
  std::string indented;
  std::istringstream in(script);
  for (std::string line; std::getline(in, line);) indented += "        " + line + "\n";
  return "  - name: " + name + "\n    exec: /bin/sh\n    transport_args: false\n" + extra +
         "    args:\n      - -c\n      - |\n" + indented;
}

std::string nodeSet(const std::string& nodes, const std::string& head = "domain: 50\ngrace_period_s: 1\n") {
  return head + "nodes:\n" + nodes;
}

std::size_t findLine(const std::vector<std::string>& lines, const std::string& text) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(text) != std::string::npos) return i;
  }
  return lines.size();
}

const std::string kOptional = "    required: false\n";
const std::string kReadyUp = "    ready: '^up$'\n";
// Ready once its pid is on record, so that the test can check that it is gone afterwards.
const std::string kSleeper = "echo $$ >> \"$D/pids\"; echo up; exec sleep 30";
const std::string kSleeperEnv = "    env: {D: \"${yaml_dir}\"}\n" + kReadyUp;

TEST_F(LaunchTest, PrefixesEveryLineAndNeverSplitsOne) {
  const std::string burst = "i=0; while [ $i -lt 300 ]; do echo \"$0 line $i end\"; i=$((i+1)); done\n";
  auto yaml = writeFile(
      "set.yaml", nodeSet(shNode("a", "printf 'first '; sleep 0.2; echo half\n" + burst, kOptional) +
                          shNode("long_name", burst + "echo oops >&2\nprintf 'no newline'", kOptional)));
  ASSERT_EQ(run({yaml.string()}), 0);
  const auto lines = outputLines();
  const std::regex shape(R"(^\[(a        |long_name|launch   )\] .*$)");
  std::size_t a_lines = 0, long_lines = 0;
  for (const auto& line : lines) {
    EXPECT_TRUE(std::regex_match(line, shape)) << "unprefixed or misaligned: " << line;
    a_lines += line.find("line ") != std::string::npos && line.rfind("[a ", 0) == 0;
    long_lines += line.find("line ") != std::string::npos && line.rfind("[long_name]", 0) == 0;
    if (line.find(" line ") != std::string::npos) {
      EXPECT_THAT(line, HasSubstr(" end")) << "split line";
    }
  }
  EXPECT_EQ(a_lines, 300u);
  EXPECT_EQ(long_lines, 300u);
  EXPECT_LT(findLine(lines, "[a        ] first half"), lines.size()) << "a partial write was not joined";
  EXPECT_LT(findLine(lines, "[long_name] oops"), lines.size()) << "stderr is not relayed";
  EXPECT_LT(findLine(lines, "[long_name] no newline"), lines.size()) << "last partial line lost";
}

TEST_F(LaunchTest, StartsDependentsOnlyWhenTheirDependenciesAreReady) {
  const std::string server =
      "sleep 0.3; touch \"$D/server_up\"; echo 'server: listening on 42'; exec sleep 30";
  const std::string client =
      "if [ -f \"$D/server_up\" ]; then echo saw-server; else echo too-early; fi\n"
      "touch \"$D/client_up\"; echo client ok; exec sleep 30";
  const std::string last = "[ -f \"$D/client_up\" ] && echo saw-client; exit 0";
  const std::string env = "    env: {D: \"${yaml_dir}\"}\n";
  auto yaml = writeFile(
      "set.yaml", nodeSet(shNode("last", last, env + "    after: [client]\n    exit_with: true\n") +
                          shNode("client", client, env + "    after: server\n    ready: 'client ok'\n") +
                          shNode("server", server, env + "    ready: 'listening on [0-9]+'\n")));
  ASSERT_EQ(run({yaml.string()}), 0);
  const auto lines = outputLines();
  EXPECT_LT(findLine(lines, "[client] saw-server"), lines.size());
  EXPECT_LT(findLine(lines, "[last  ] saw-client"), lines.size());
  EXPECT_LT(findLine(lines, "server ready"), findLine(lines, "started client"));
  EXPECT_LT(findLine(lines, "client ready"), findLine(lines, "started last"));
  EXPECT_LT(findLine(lines, "all 3 node(s) ready"), lines.size());
}

TEST_F(LaunchTest, RequiredNodeDeathStopsAllOthersAndLeavesNoOrphan) {
  const std::string pid = "echo $$ >> \"$D/pids\"\n";
  const std::string env = "    env: {D: \"${yaml_dir}\"}\n";
  auto yaml = writeFile(
      "set.yaml",
      nodeSet(
          shNode("plain", pid + "echo up; exec sleep 30", env + kReadyUp) +
          shNode("parent", pid + "sleep 30 &\necho $! >> \"$D/pids\"\necho up; wait", env + kReadyUp) +
          shNode("deaf", pid + "trap '' INT TERM\necho up\nwhile true; do sleep 0.05; done", env + kReadyUp) +
          shNode("victim", "sleep 0.4; exit 7", "    after: [plain, parent, deaf]\n")));
  const int code = run({yaml.string(), "--grace", "0.5"});
  EXPECT_NE(code, 0);
  EXPECT_EQ(code, 1);
  EXPECT_THAT(output(), HasSubstr("required node victim died (exit code 7)"));
  EXPECT_THAT(output(), HasSubstr("sending SIGKILL"));  // deaf ignores the stop signal
  const auto pids = readPids("pids");
  EXPECT_EQ(pids.size(), 4u);
  EXPECT_TRUE(waitGone(pids, std::chrono::seconds(1))) << "a node outlived the launcher";
  EXPECT_TRUE(liveChildren().empty()) << "an orphan was left behind";
}

TEST_F(LaunchTest, InterruptStopsAllNodesOnceAndExits130) {
  const std::string env = "    env: {D: \"${yaml_dir}\"}\n";
  const std::string counting =
      "echo $$ >> \"$D/pids\"\nn=0\ntrap 'n=$((n+1)); echo \"interrupt $n\"' INT\n"
      "echo up\nwhile true; do sleep 0.05; done";
  auto yaml = writeFile("set.yaml", nodeSet(shNode("counter", counting, env + kReadyUp) +
                                                shNode("sleeper", kSleeper, env + kReadyUp),
                                            "domain: 51\ngrace_period_s: 0.5\n"));
  start({yaml.string()});
  ASSERT_TRUE(waitForOutput("all 2 node(s) ready"));
  // Like a terminal's Ctrl-C: the signal goes to the launcher's whole process group.
  ASSERT_EQ(::kill(-launcherPid(), SIGINT), 0);
  EXPECT_EQ(wait(), 130);
  EXPECT_THAT(output(), HasSubstr("[counter] interrupt 1"));
  EXPECT_THAT(output(), Not(HasSubstr("interrupt 2"))) << "SIGINT reached a node twice";
  EXPECT_THAT(output(), HasSubstr("sleeper stopped (signal 2"));
  EXPECT_TRUE(waitGone(readPids("pids"), std::chrono::seconds(1)));
  EXPECT_TRUE(liveChildren().empty());
}

TEST_F(LaunchTest, TerminateStopsAllNodesAndExits143) {
  auto yaml = writeFile("set.yaml", nodeSet(shNode("sleeper", kSleeper, kSleeperEnv)));
  start({yaml.string()});
  ASSERT_TRUE(waitForOutput("all 1 node(s) ready"));
  ASSERT_EQ(::kill(launcherPid(), SIGTERM), 0);
  EXPECT_EQ(wait(), 143);
  EXPECT_TRUE(waitGone(readPids("pids"), std::chrono::seconds(1)));
}

TEST_F(LaunchTest, KilledLauncherTakesItsNodesAlong) {
  auto yaml = writeFile("set.yaml", nodeSet(shNode("sleeper", kSleeper, kSleeperEnv)));
  start({yaml.string()});
  ASSERT_TRUE(waitForOutput("all 1 node(s) ready"));
  ASSERT_EQ(::kill(launcherPid(), SIGKILL), 0);
  EXPECT_EQ(wait(), 128 + SIGKILL);
  EXPECT_TRUE(waitGone(readPids("pids"))) << "PR_SET_PDEATHSIG did not stop the node";
}

class ExitWithTest : public LaunchTest, public ::testing::WithParamInterface<int> {};

TEST_P(ExitWithTest, LauncherExitsWithTheNodesExitCode) {
  const int code = GetParam();
  auto yaml =
      writeFile("set.yaml", nodeSet(shNode("robot", "exec sleep 30") +
                                    shNode("monitor", "sleep 0.2; echo reached; exit " + std::to_string(code),
                                           "    exit_with: true\n    after: [robot]\n")));
  EXPECT_EQ(run({yaml.string()}), code);
  EXPECT_THAT(output(), HasSubstr("[monitor] reached"));
  EXPECT_THAT(output(), HasSubstr("robot stopped"));
}

INSTANTIATE_TEST_SUITE_P(Codes, ExitWithTest, ::testing::Values(0, 3, 42));

TEST_F(LaunchTest, ReadyTimeoutStopsTheLaunch) {
  auto yaml = writeFile("set.yaml", nodeSet(shNode("mute", "exec sleep 30",
                                                   "    ready: 'never printed'\n    ready_timeout_s: 0.3\n") +
                                            shNode("later", "echo started", "    after: [mute]\n")));
  EXPECT_EQ(run({yaml.string()}), 1);
  EXPECT_THAT(output(), HasSubstr("mute not ready after"));
  EXPECT_THAT(output(), Not(HasSubstr("started later")));
}

TEST_F(LaunchTest, SubstitutesVariablesAndPassesTransportSettings) {
  writeFile("show.sh",
            "#!/bin/sh\necho \"args: $*\"\necho \"env: $DTRRT_DDS $DTRRT_DOMAIN $DTRRT_NAMESPACE $EXTRA\"\n",
            true);
  auto yaml =
      writeFile("set.yaml",
                "domain: 52\nnamespace: robot1\ndds: fastdds\n"
                "vars: {goal: '1,2', map: '${yaml_dir}/map.yaml'}\n"
                "nodes:\n"
                "  - name: a\n    exec: show.sh\n    required: false\n"
                "    args: ['--goal=${goal}', '${map}', '${domain}/${namespace}/${dds}', '$${literal}']\n"
                "    env: {EXTRA: 'bin=${bin_dir}'}\n"
                "  - name: b\n    exec: ./show.sh\n    dds: cyclonedds\n    required: false\n"
                "    transport_args: false\n    args: ['${dds}', '${node}']\n");
  ASSERT_EQ(run({"--set", "goal=5,6", yaml.string(), "--domain", "53", "--namespace", "r2"}), 0);
  const std::string dir = dir_.string();
  const std::string bin = std::filesystem::path(DTRRT_LAUNCH_EXE).parent_path().string();
  EXPECT_THAT(output(), HasSubstr("[a     ] args: --goal=5,6 " + dir +
                                  "/map.yaml 53/r2/fastdds ${literal} "
                                  "--dds fastdds --domain 53 --namespace r2"));
  EXPECT_THAT(output(), HasSubstr("[a     ] env: fastdds 53 r2 bin=" + bin));
  EXPECT_THAT(output(), HasSubstr("[b     ] args: cyclonedds b\n"));
  EXPECT_THAT(output(), HasSubstr("[b     ] env: cyclonedds 53 r2"));
}

// Three robots, each finishing its own run at its own time: the launch ends when the last one has.
const std::string kFleetHead = "domain: 60\nnamespace: fleet\ngrace_period_s: 1\nrobots:\n  count: 3\n";
const std::string kRobotRun =
    "sleep 0.${robot_index}\necho \"ns=$DTRRT_NAMESPACE robot=${robot}\"\nexit ${code}";
const std::string kPerRobotExitWith = "    per_robot: true\n    exit_with: true\n    after: [hub]\n";

TEST_F(LaunchTest, FleetRunsEveryRobotInItsNamespaceUntilAllHaveFinished) {
  auto yaml = writeFile("set.yaml", nodeSet(shNode("hub", "echo up; exec sleep 30", kReadyUp) +
                                                shNode("run", kRobotRun, kPerRobotExitWith),
                                            kFleetHead + "vars: {code: '0'}\n"));
  EXPECT_EQ(run({yaml.string()}), 0);
  for (const std::string k : {"1", "2", "3"}) {
    EXPECT_THAT(output(), HasSubstr("[run_" + k + " ] ns=fleet/robot" + k + " robot=robot" + k + "\n"));
  }
  EXPECT_THAT(output(), HasSubstr("last exit_with instance of run"));
  EXPECT_THAT(output(), HasSubstr("hub stopped"));
  EXPECT_TRUE(liveChildren().empty());
}

TEST_F(LaunchTest, FleetExitsWithTheFirstFailingRobotsCodeOnceAllHaveFinished) {
  auto yaml = writeFile(
      "set.yaml",
      nodeSet(shNode("hub", "echo up; exec sleep 30", kReadyUp) + shNode("run", kRobotRun, kPerRobotExitWith),
              kFleetHead + "  slots: [{code: '0'}, {code: '3'}, {code: '5'}]\n"));
  EXPECT_EQ(run({yaml.string()}), 3);
  EXPECT_THAT(output(), HasSubstr("[run_3 ] ns=fleet/robot3 robot=robot3"));  // it was waited for
}

struct BadSet {
  const char* label;
  std::string yaml;  // empty: the file does not exist
  std::string error;
};

void PrintTo(const BadSet& bad, std::ostream* os) {
  *os << bad.label;
}

class BadNodeSetTest : public LaunchTest, public ::testing::WithParamInterface<BadSet> {};

TEST_P(BadNodeSetTest, FailsWithAClearMessageAndStartsNothing) {
  const auto& bad = GetParam();
  const auto path = bad.yaml.empty() ? dir_ / "missing.yaml" : writeFile("set.yaml", bad.yaml);
  EXPECT_EQ(run({path.string()}), 2);
  EXPECT_THAT(output(), HasSubstr(bad.error));
  EXPECT_THAT(output(), Not(HasSubstr("started")));
}

const std::string kEcho = "    exec: /bin/echo\n";

INSTANTIATE_TEST_SUITE_P(
    Errors, BadNodeSetTest,
    ::testing::Values(
        BadSet{"missing_file", "", "does not exist"},
        BadSet{"malformed", "nodes: [ {name: a, exec: x\n", "malformed YAML at line"},
        BadSet{"not_a_map", "- a\n- b\n", "must be a YAML map"},
        BadSet{"no_nodes", "domain: 50\n", "non-empty 'nodes' list"},
        BadSet{"missing_exec", "nodes:\n  - name: a\n    exec: no_such_program_xyz\n",
               "executable 'no_such_program_xyz' not found"},
        BadSet{"duplicate", "nodes:\n  - name: a\n" + kEcho + "  - name: a\n" + kEcho,
               "duplicate node name 'a'"},
        BadSet{"cycle",
               "nodes:\n  - name: a\n" + kEcho + "    after: [b]\n  - name: b\n" + kEcho + "    after: [a]\n",
               "cycle in 'after': a -> b -> a"},
        BadSet{"unknown_after", "nodes:\n  - name: a\n" + kEcho + "    after: [ghost]\n",
               "unknown node 'ghost'"},
        BadSet{"bad_vendor", "dds: rti\nnodes:\n  - name: a\n" + kEcho,
               "line 1: 'dds' must be fastdds or cyclonedds"},
        BadSet{"bad_type", "nodes:\n  - name: a\n" + kEcho + "    required: maybe\n",
               "line 4: 'required' must be"},
        BadSet{"unknown_var", "nodes:\n  - name: a\n" + kEcho + "    args: ['${nope}']\n",
               "unknown variable '${nope}'"},
        BadSet{"bad_regex", "nodes:\n  - name: a\n" + kEcho + "    ready: '(['\n", "not a valid regex"},
        BadSet{"domain_range", "domain: 999\nnodes:\n  - name: a\n" + kEcho, "domain 999 is outside"}),
    [](const auto& p) { return std::string(p.param.label); });

TEST_F(LaunchTest, UnknownKeysAreWarnedAboutButDoNotStopTheLaunch) {
  auto yaml =
      writeFile("set.yaml", "colour: blue\nnodes:\n  - name: a\n    exec: /bin/echo\n    requird: false\n");
  EXPECT_EQ(run({yaml.string()}), 1);  // a, required, exits: that is a failure, but after it ran
  EXPECT_THAT(output(), HasSubstr("warning: " + yaml.string() + ": line 1: unknown key 'colour'"));
  EXPECT_THAT(output(), HasSubstr("line 5: unknown key 'requird' in node 'a'"));
  EXPECT_THAT(output(), HasSubstr("started a"));
}

TEST_F(LaunchTest, ExecFailureIsReportedAndStopsTheLaunch) {
  writeFile("broken.sh", "#!/nonexistent/interpreter\n", true);
  const auto yaml =
      writeFile("set.yaml", nodeSet(shNode("sleeper", kSleeper, kSleeperEnv) +
                                    "  - name: broken\n    exec: broken.sh\n    after: [sleeper]\n"));
  EXPECT_EQ(run({yaml.string()}), 1);
  EXPECT_THAT(output(), HasSubstr("broken: cannot exec " + (dir_ / "broken.sh").string()));
  EXPECT_THAT(output(), HasSubstr("sleeper stopped"));
  EXPECT_TRUE(waitGone(readPids("pids")));
}

TEST_F(LaunchTest, OneShotStepThatSucceedsCountsAsReady) {
  const auto yaml = writeFile(
      "set.yaml",
      nodeSet(shNode("prepare", "sleep 0.2; echo data > \"$D/prepared\"",
                     "    env: {D: \"${yaml_dir}\"}\n    required: false\n    ready: 'never'\n") +
              shNode("user", "cat \"$D/prepared\"",
                     "    env: {D: \"${yaml_dir}\"}\n    after: [prepare]\n    exit_with: true\n")));
  EXPECT_EQ(run({yaml.string()}), 0);
  EXPECT_THAT(output(), HasSubstr("prepare ready (finished"));
  EXPECT_THAT(output(), HasSubstr("[user   ] data"));
}

TEST_F(LaunchTest, BadCommandLineIsAConfigurationError) {
  const auto yaml = writeFile("set.yaml", nodeSet(shNode("a", "exit 0")));
  EXPECT_EQ(run({yaml.string(), "--domain", "999"}), 2);
  EXPECT_EQ(run({yaml.string(), "--dds", "rti"}), 2);
  EXPECT_EQ(run({yaml.string(), "--set", "novalue"}), 2);
  EXPECT_EQ(run({"--dry-run"}), 2);
  EXPECT_THAT(output(), Not(HasSubstr("started")));
  EXPECT_EQ(run({"--help"}), 0);
}

// The example in tools/launch/examples (the README points at it) keeps working.
TEST_F(LaunchTest, ShippedExampleRunsToItsEnd) {
  EXPECT_EQ(run({DTRRT_LAUNCH_EXAMPLES "/hello.yaml", "--set", "greeting=hi", "--domain", "59"}), 0);
  EXPECT_THAT(output(), HasSubstr("[server ] listening on domain 59"));
  EXPECT_THAT(output(), HasSubstr("[client ] hi from client on cyclonedds"));
  EXPECT_THAT(output(), HasSubstr("[monitor] goal reached"));
  EXPECT_TRUE(liveChildren().empty());
}

}  // namespace
}  // namespace dtrrt::launch::testing
