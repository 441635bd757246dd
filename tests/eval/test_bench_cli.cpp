// dtrrt_bench end to end on tiny scenarios written to a temporary directory.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("dtrrt_bench_cli_" + std::to_string(std::random_device{}()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(path / name, std::ios::binary) << content;
    return (path / name).string();
  }
  std::string read(const std::string& name) const {
    std::ifstream in(path / name, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

// 4 m x 2 m room at 5 cm with a wall all around (PGM 0 = occupied, 254 = free).
std::string roomPgm() {
  const int w = 80, h = 40;
  std::string px(static_cast<std::size_t>(w) * h, static_cast<char>(254));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1) px[static_cast<std::size_t>(y) * w + x] = 0;
    }
  }
  return "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n" + px;
}

void writeTinyScenario(const TempDir& dir, const std::string& name, const std::string& goal) {
  dir.write("room.pgm", roomPgm());
  dir.write("room.map.yaml",
            "image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
            "free_thresh: 0.196\n");
  dir.write("robot.yaml",
            "name: paper_sim\nradius: 0.25\nmax_linear_velocity: 1.0\nmax_angular_velocity: 30.0\n"
            "max_linear_acceleration: 0.6\nmax_angular_acceleration: 30.0\n");
  dir.write(name + ".scenario.yaml",
            "name: " + name + "\nmap: room.map.yaml\nstart: {x: 0.6, y: 1.0, theta: 0.0}\ngoal: " + goal +
                "\ntime_limit_s: 3.0\n");
}

int runBench(const TempDir& dir, const std::string& args) {
  const std::string cmd = std::string("\"") + DTRRT_BENCH_EXE + "\" --no-progress " + args + " > \"" +
                          (dir.path / "out.txt").string() + "\" 2> \"" + (dir.path / "err.txt").string() +
                          "\"";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

const char* kHeader =
    "scenario,planner,seed,solved,plan_time_s,travel_time_s,travel_at_100ms_s,travel_at_1s_s,iterations,"
    "workspace_nodes,state_nodes";

}  // namespace

TEST(BenchCli, FirstSolutionWritesTablesCsvAndPictures) {
  TempDir dir;
  writeTinyScenario(dir, "tiny", "{x: 3.4, y: 1.0, radius: 0.3}");
  const std::string scenario = (dir.path / "tiny.scenario.yaml").string();
  const std::string csv = (dir.path / "runs.csv").string();
  ASSERT_EQ(runBench(dir, "--seeds 2 --first --csv " + csv + " --svg-dir " + (dir.path / "svg").string() +
                              " " + scenario),
            0)
      << dir.read("err.txt");
  const auto rows = lines(dir.read("runs.csv"));
  ASSERT_EQ(rows.size(), 5U) << dir.read("runs.csv");
  EXPECT_EQ(rows[0], kHeader);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const auto f = fields(rows[k]);
    ASSERT_EQ(f.size(), 11U) << rows[k];
    EXPECT_EQ(f[0], "tiny");
    EXPECT_EQ(f[1], k <= 2 ? "dtrrt" : "rrt");
    EXPECT_EQ(f[2], std::to_string((k - 1) % 2));
    EXPECT_EQ(f[6], "");  // travel_at_100ms does not apply with --first
    EXPECT_EQ(f[7], "");
    if (f[1] == "dtrrt") {
      EXPECT_EQ(f[3], "1") << rows[k];                     // an open 4 m room is solved at once
      EXPECT_GE(std::stod(f[5]), 2.5 + 1.0 / 1.2 - 1e-9);  // never below the lower bound (2.5 m path)
    }
  }
  const std::string out = dir.read("out.txt");
  EXPECT_NE(out.find("=== tiny"), std::string::npos) << out;
  EXPECT_NE(out.find("lower bound: path 2.500 m"), std::string::npos) << out;
  EXPECT_NE(out.find("plan time (s)"), std::string::npos);
  EXPECT_NE(out.find("DT-RRT / RRT"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir.path / "svg" / "tiny_dtrrt.svg"));
  EXPECT_TRUE(fs::exists(dir.path / "svg" / "tiny_rrt.svg"));
}

TEST(BenchCli, BudgetModeRecordsTheMarks) {
  TempDir dir;
  writeTinyScenario(dir, "tiny", "{x: 3.4, y: 1.0, radius: 0.3}");
  const std::string csv = (dir.path / "runs.csv").string();
  ASSERT_EQ(runBench(dir, "--planner dtrrt --seeds 1 --budget-s 0.2 --clock cpu --csv " + csv + " " +
                              (dir.path / "tiny.scenario.yaml").string()),
            0)
      << dir.read("err.txt");
  const auto rows = lines(dir.read("runs.csv"));
  ASSERT_EQ(rows.size(), 2U);
  const auto f = fields(rows[1]);
  ASSERT_EQ(f.size(), 11U);
  EXPECT_NE(f[6], "");  // the 100 ms mark applies
  EXPECT_EQ(f[7], "");  // a 0.2 s budget never reaches the 1 s mark
  EXPECT_NE(dir.read("out.txt").find("travel@100ms (s)"), std::string::npos);
  EXPECT_NE(dir.read("out.txt").find("CPU clock"), std::string::npos);
}

TEST(BenchCli, BadScenariosAreReportedAndTheOthersStillRun) {
  TempDir dir;
  writeTinyScenario(dir, "tiny", "{x: 3.4, y: 1.0, radius: 0.3}");
  writeTinyScenario(dir, "blocked", "{x: 3.99, y: 1.0, radius: 0.3}");  // goal in the wall
  dir.write("broken.scenario.yaml", "name: [unclosed\n");
  const std::string csv = (dir.path / "runs.csv").string();
  const int rc = runBench(dir, "--planner dtrrt --seeds 1 --first --csv " + csv + " " +
                                   (dir.path / "missing.scenario.yaml").string() + " " +
                                   (dir.path / "broken.scenario.yaml").string() + " " +
                                   (dir.path / "blocked.scenario.yaml").string() + " " +
                                   (dir.path / "tiny.scenario.yaml").string());
  EXPECT_EQ(rc, 1);
  const std::string err = dir.read("err.txt");
  EXPECT_NE(err.find("missing.scenario.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("broken.scenario.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("goal"), std::string::npos) << err;
  EXPECT_NE(err.find("3 of 4 scenarios failed"), std::string::npos) << err;
  const auto rows = lines(dir.read("runs.csv"));
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[1].rfind("tiny,dtrrt,0,", 0), 0U) << rows[1];
}

// The CSV and the pictures are written to a temporary file and renamed: none is left behind, an old CSV is
// replaced whole, and a CSV that cannot be written stops the run before any planning, naming the path.
TEST(BenchCli, OutputFilesAreReplacedWholeAndAnUnwritableCsvStopsTheRun) {
  TempDir dir;
  writeTinyScenario(dir, "tiny", "{x: 3.4, y: 1.0, radius: 0.3}");
  const std::string csv = dir.write("runs.csv", "an old file\n");
  const std::string scenario = (dir.path / "tiny.scenario.yaml").string();
  ASSERT_EQ(runBench(dir, "--planner dtrrt --seeds 1 --first --csv " + csv + " --svg-dir " +
                              (dir.path / "svg").string() + " " + scenario),
            0)
      << dir.read("err.txt");
  EXPECT_EQ(lines(dir.read("runs.csv")).at(0), kHeader);
  EXPECT_EQ(lines(dir.read("runs.csv")).size(), 2U);
  for (const auto& entry : fs::recursive_directory_iterator(dir.path)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();
  }

  const std::string nowhere = (dir.path / "no" / "such" / "runs.csv").string();
  EXPECT_EQ(runBench(dir, "--planner dtrrt --seeds 1 --first --csv " + nowhere + " " + scenario), 2);
  const std::string err = dir.read("err.txt");
  EXPECT_NE(err.find(nowhere), std::string::npos) << err;
  EXPECT_NE(err.find("No such file or directory"), std::string::npos) << err;
  EXPECT_EQ(dir.read("out.txt").find("=== tiny"), std::string::npos) << "planned despite the unwritable CSV";
}

TEST(BenchCli, BadCommandLinesExitWithUsageErrors) {
  TempDir dir;
  EXPECT_EQ(runBench(dir, "--first --budget-s 1 x.scenario.yaml"), 2);
  EXPECT_EQ(runBench(dir, "--planner astar x.scenario.yaml"), 2);
  EXPECT_EQ(runBench(dir, "--seeds 0 x.scenario.yaml"), 2);
  EXPECT_EQ(runBench(dir, "--clock sundial x.scenario.yaml"), 2);
  EXPECT_EQ(runBench(dir, ""), 2);
}
