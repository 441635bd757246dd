// Every node starts the same way (runtime::runNodeMain): it logs the parameters in force, and refuses with
// exit code 2 and a message naming the problem a misspelled key, a missing robot file, or a bad value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "dtrrt/proc/child_process.hpp"

namespace {

using namespace std::chrono_literals;
using dtrrt::proc::ChildProcess;

struct Outcome {
  int code = -1;
  std::string output;
};

Outcome start(std::vector<std::string> argv) {
  argv.insert(argv.end(), {"--domain", "79"});
  auto c = ChildProcess::spawn(argv);
  EXPECT_NE(c, nullptr);
  if (c == nullptr) return {};
  Outcome r;
  r.code = c->waitExit(20s).value_or(-1);
  r.output = c->output();
  return r;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("dtrrt_startup_" + name);
  std::ofstream(path) << text;
  return path.string();
}

const std::string kRobot = std::string(DTRRT_SCENARIOS_DIR) + "/robot.yaml";

TEST(NodeStartup, EveryNodeThatNeedsTheRobotFileSaysSo) {
  for (const char* bin : {DTRRT_PLANNER_BIN, DTRRT_SIM_BIN, DTRRT_MISSION_BIN}) {
    const Outcome r = start({bin});
    EXPECT_EQ(r.code, 2) << bin << "\n" << r.output;
    EXPECT_NE(r.output.find("robot_file is required"), std::string::npos) << bin << "\n" << r.output;
  }
}

TEST(NodeStartup, TheParametersInForceAreLogged) {
  const Outcome r = start({DTRRT_PLANNER_BIN, "--planner-step-length", "1.25"});
  EXPECT_NE(r.output.find("parameters in force:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("planner.step_length=1.25"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exec.goal_radius=0.5"), std::string::npos) << r.output;
}

TEST(NodeStartup, AMisspelledPlannerKeyIsAnErrorThatNamesIt) {
  const std::string params = writeFile("planner.yaml", "planner:\n  stpe_length: 2.0\n");
  const Outcome r = start({DTRRT_PLANNER_BIN, "--robot", kRobot, "--planner-params", params});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown key 'planner.stpe_length'"), std::string::npos) << r.output;
  const std::string config = writeFile("config.yaml", "planner:\n  goal_biass: 0.2\n");
  const Outcome c = start({DTRRT_PLANNER_BIN, "--robot", kRobot, "--config", config});
  EXPECT_EQ(c.code, 2) << c.output;
  EXPECT_NE(c.output.find("unknown key 'planner.goal_biass'"), std::string::npos) << c.output;
}

TEST(NodeStartup, ABadPlannerValueIsRefusedWithItsKey) {
  const Outcome r = start({DTRRT_PLANNER_BIN, "--robot", kRobot, "--planner-goal-bias", "3"});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("goal_bias"), std::string::npos) << r.output;
}

TEST(NodeStartup, MappingAndLocalizationUseTheSameMain) {
  const Outcome m = start({DTRRT_MAPPING_BIN, "--map", "/nonexistent/map.yaml"});
  EXPECT_EQ(m.code, 2) << m.output;
  EXPECT_NE(m.output.find("parameters in force:"), std::string::npos) << m.output;
  EXPECT_NE(m.output.find("/nonexistent/map.yaml"), std::string::npos) << m.output;
  const Outcome l = start({DTRRT_LOCALIZATION_BIN, "--noise-rate-hz", "-1"});
  EXPECT_EQ(l.code, 2) << l.output;
  EXPECT_NE(l.output.find("parameters in force:"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("rate_hz"), std::string::npos) << l.output;
}

}  // namespace
