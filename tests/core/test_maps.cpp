// Map loading, grids and the distance field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "dtrrt/core/distance_field.hpp"
#include "dtrrt/core/map_loader.hpp"
#include "dtrrt/core/params.hpp"
#include "dtrrt/core/scenario.hpp"

using namespace dtrrt::core;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("dtrrt_core_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            std::to_string(std::random_device{}()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(path / name, std::ios::binary) << content;
    return (path / name).string();
  }
};

const std::string kYaml =
    "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: "
    "0.196\n";

}  // namespace

TEST(MapLoader, P5RowOrderThresholdsAndOrigin) {
  TempDir dir;
  // 3x2 image, top row: black, white, mid-grey; bottom row: white, white, black.
  std::string pgm = "P5\n# comment\n3 2\n255\n";
  pgm += std::string{'\x00', '\xfe', '\x80', '\xfe', '\xfe', '\x00'};
  dir.write("m.pgm", pgm);
  auto g = loadMap(dir.write("m.yaml", kYaml));
  ASSERT_TRUE(g.ok()) << g.error();
  EXPECT_EQ(g->width, 3);
  EXPECT_EQ(g->height, 2);
  EXPECT_DOUBLE_EQ(g->origin.x, 1.0);
  EXPECT_DOUBLE_EQ(g->origin.y, 2.0);
  // Image row 0 (top) is grid row 1.
  EXPECT_EQ(g->at(0, 1), kOccupied);
  EXPECT_EQ(g->at(1, 1), kFree);
  EXPECT_EQ(g->at(2, 1), kUnknown);  // p = 0.498: between the thresholds
  EXPECT_EQ(g->at(0, 0), kFree);
  EXPECT_EQ(g->at(2, 0), kOccupied);
  int i = 0, j = 0;
  g->worldToCell(2.2, 2.9, i, j);
  EXPECT_EQ(i, 2);
  EXPECT_EQ(j, 1);
}

TEST(MapLoader, P2AndNegate) {
  TempDir dir;
  dir.write("m.pgm", "P2\n2 1\n15\n0 15\n");
  std::string yaml = kYaml;
  yaml.replace(yaml.find("negate: 0"), 9, "negate: 1");
  auto g = loadMap(dir.write("m.yaml", yaml));
  ASSERT_TRUE(g.ok()) << g.error();
  EXPECT_EQ(g->at(0, 0), kFree);      // negated: black is free
  EXPECT_EQ(g->at(1, 0), kOccupied);  // and white occupied
}

TEST(MapLoader, BadFilesGiveClearErrors) {
  TempDir dir;
  auto missing = loadMap((dir.path / "nope.yaml").string());
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("not found"), std::string::npos) << missing.error();

  auto badYaml = loadMap(dir.write("bad.yaml", "image: [unclosed\n"));
  EXPECT_FALSE(badYaml.ok());
  EXPECT_NE(badYaml.error().find("YAML"), std::string::npos) << badYaml.error();

  auto noRes = loadMap(dir.write("nores.yaml", "image: m.pgm\norigin: [0,0,0]\n"));
  EXPECT_FALSE(noRes.ok());
  EXPECT_NE(noRes.error().find("resolution"), std::string::npos) << noRes.error();

  auto noImage = loadMap(dir.write("noimg.yaml", kYaml));
  EXPECT_FALSE(noImage.ok());
  EXPECT_NE(noImage.error().find("m.pgm"), std::string::npos) << noImage.error();

  dir.write("m.pgm", "P5\n10 10\n255\n" + std::string(50, '\0'));
  auto truncated = loadMap(dir.write("t.yaml", kYaml));
  EXPECT_FALSE(truncated.ok());
  EXPECT_NE(truncated.error().find("truncated"), std::string::npos) << truncated.error();

  dir.write("m.pgm", "P5\nten 10\n255\n");
  auto header = loadMap(dir.write("h.yaml", kYaml));
  EXPECT_FALSE(header.ok());
  EXPECT_NE(header.error().find("header"), std::string::npos) << header.error();

  dir.write("m.pgm", "GIF89a....");
  EXPECT_FALSE(loadMap(dir.write("g.yaml", kYaml)).ok());

  dir.write("m.pgm", std::string("\x89PNG\r\n\x1a\n", 8) + "garbage");
  auto png = loadMap(dir.write("p.yaml", kYaml));
  EXPECT_FALSE(png.ok());
  EXPECT_NE(png.error().find("PNG"), std::string::npos) << png.error();

  auto neg = loadMap(dir.write("r.yaml", "image: m.pgm\nresolution: -1\norigin: [0,0,0]\n"));
  EXPECT_FALSE(neg.ok());
}

// Found by reading the code the map fuzzer runs (fuzz/map_loader) and confirmed with these inputs: a 68-byte
// PNG declaring 100000 x 100000 RGB had the loader allocate 30 GB (std::bad_alloc out of a loader that never
// throws), and a P5 header alone allocated 400 MB before it was found truncated.
TEST(MapLoader, AHugeDeclaredImageIsRefusedBeforeItIsAllocated) {
  TempDir dir;
  const std::string hugePng(
      "\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\x02\0\0\0\x27\x30\x9c\x9f"
      "\0\0\0\x0bIDAT\x78\x9c\x63\x60\x40\x05\0\0\x10\0\x01\x39\xbd\x8f\x65"
      "\0\0\0\0IEND\xae\x42\x60\x82",
      68);
  dir.write("m.pgm", hugePng);
  auto png = loadMap(dir.write("p.yaml", kYaml));
  ASSERT_FALSE(png.ok());
  EXPECT_NE(png.error().find("bad PNG size 100000x100000"), std::string::npos) << png.error();

  dir.write("m.pgm", "P5 20000 20000 255\n");
  auto pgm = loadMap(dir.write("t.yaml", kYaml));
  ASSERT_FALSE(pgm.ok());
  EXPECT_NE(pgm.error().find("truncated"), std::string::npos) << pgm.error();
}

TEST(MapLoader, PublicScenariosLoad) {
  for (const char* name : {"open", "obstacles", "narrow"}) {
    auto s = loadScenarioWithMap(std::string(DTRRT_SCENARIO_DIR) + "/" + name + ".scenario.yaml");
    ASSERT_TRUE(s.ok()) << s.error();
    EXPECT_GT(s->grid.width, 100);
    EXPECT_DOUBLE_EQ(s->grid.resolution, 0.025);
    DistanceField field(s->grid);
    const RobotLimits robot;
    EXPECT_TRUE(field.discFree(s->scenario.start.x, s->scenario.start.y, robot.radius)) << name;
    EXPECT_TRUE(field.discFree(s->scenario.goal.x, s->scenario.goal.y, robot.radius)) << name;
    EXPECT_FALSE(field.discFree(0.01, 0.01, robot.radius)) << name;  // border wall
  }
}

TEST(Params, RobotFileInDegrees) {
  auto r = loadRobotLimits(std::string(DTRRT_SCENARIO_DIR) + "/robot.yaml");
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_DOUBLE_EQ(r->radius, 0.25);
  EXPECT_DOUBLE_EQ(r->maxV, 1.0);
  EXPECT_NEAR(r->maxOmega, 30.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(r->maxAlpha, 30.0 * kPi / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(r->maxAccel, 0.6);
  TempDir dir;
  EXPECT_FALSE(loadRobotLimits(dir.write("r.yaml", "radius: -2\n")).ok());
  EXPECT_FALSE(loadRobotLimits(dir.write("r2.yaml", "radius: abc\n")).ok());
  auto p = loadPlannerParams(
      dir.write("p.yaml", "planner:\n  step_length: 2.0\n  aicardi_factor: sin_over_gamma\n"));
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_DOUBLE_EQ(p->stepLength, 2.0);
  EXPECT_EQ(p->gains.aicardiFactor, AicardiFactor::SinOverGamma);
  EXPECT_FALSE(loadPlannerParams(dir.write("p2.yaml", "goal_bias: 3\n")).ok());
  // A misspelled key is an error that names it; a robot file's own keys are not.
  auto typo = loadPlannerParams(dir.write("p3.yaml", "planner:\n  stpe_length: 2.0\n"));
  ASSERT_FALSE(typo.ok());
  EXPECT_NE(typo.error().find("stpe_length"), std::string::npos) << typo.error();
  EXPECT_FALSE(loadPlannerParams(dir.write("p4.yaml", "goal_biass: 0.1\n")).ok());
  EXPECT_TRUE(loadPlannerParams(dir.write("p5.yaml", "name: r\nradius: 0.3\nstep_length: 1.0\n")).ok());
}

TEST(DistanceField, MatchesBruteForceOnRandomGrid) {
  std::mt19937 rng(7);
  OccupancyGrid g;
  g.width = 37;
  g.height = 23;
  g.resolution = 0.1;
  g.cells.resize(static_cast<std::size_t>(g.width) * g.height);
  for (auto& c : g.cells) c = (rng() % 13 == 0) ? kOccupied : ((rng() % 17 == 0) ? kUnknown : kFree);
  for (bool unknownIsOccupied : {true, false}) {
    DistanceField f(g, {unknownIsOccupied, 50});
    for (int j = 0; j < g.height; ++j) {
      for (int i = 0; i < g.width; ++i) {
        double best = std::numeric_limits<double>::infinity();
        for (int b = 0; b < g.height; ++b) {
          for (int a = 0; a < g.width; ++a) {
            const auto c = g.at(a, b);
            if (c >= 50 || (c < 0 && unknownIsOccupied))
              best = std::min(best, std::hypot(a - i, b - j) * 0.1);
          }
        }
        ASSERT_NEAR(f.cellDistance(i, j), best, 1e-5) << i << "," << j;
      }
    }
  }
}

TEST(DistanceField, ClearanceIsConservativeAndPatchUpdates) {
  OccupancyGrid g =
      gridFromAscii({"..........", "..........", "....#.....", "..........", ".........."}, 0.1);
  DistanceField f(g);
  // The obstacle square is [0.4,0.5]x[0.2,0.3]. A point 0.25 m to its right: x = 0.75.
  EXPECT_LE(f.clearance(0.75, 0.25), 0.25 + 1e-9);
  EXPECT_GT(f.clearance(0.75, 0.25), 0.25 - 0.1 * std::sqrt(2.0) - 0.05);
  EXPECT_FALSE(f.discFree(0.45, 0.25, 0.01));
  EXPECT_FALSE(f.discFree(-0.1, 0.25, 0.01));  // outside the map
  EXPECT_FALSE(f.discFree(std::nan(""), 0.25, 0.01));
  // Clear the obstacle with a patch, add another one.
  EXPECT_TRUE(f.applyPatch(4, 2, 1, 1, {kFree}).ok());
  EXPECT_TRUE(f.applyPatch(0, 0, 1, 1, {kOccupied}).ok());
  EXPECT_GT(f.clearance(0.45, 0.25), 0.2);
  EXPECT_FALSE(f.discFree(0.05, 0.05, 0.01));
  EXPECT_FALSE(f.applyPatch(9, 4, 2, 1, {kFree, kFree}).ok());  // outside
  EXPECT_FALSE(f.applyPatch(0, 0, 2, 2, {kFree}).ok());         // wrong size
}

// Found by fuzz/dds_cyclonedds (a map_msgs/OccupancyGridUpdate): an empty patch far out passed the size
// check, and x + width overflowed an int (undefined; here it wrapped negative and the patch was "inside").
TEST(OccupancyGrid, APatchWhoseEndOverflowsIsRefused) {
  OccupancyGrid g = gridFromAscii({"....", "...."}, 0.1);
  auto r = g.applyPatch(1828716544, 0, 1526726656, 0, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("outside"), std::string::npos) << r.error();
  EXPECT_FALSE(g.applyPatch(0, 2147483647, 0, 1, {}).ok());
  EXPECT_FALSE(DistanceField(g).applyPatch(1828716544, 0, 1526726656, 0, {}).ok());
}

namespace {

void expectSameField(const DistanceField& local, const DistanceField& full, int step) {
  const OccupancyGrid& g = full.grid();
  for (int j = 0; j < g.height; ++j) {
    for (int i = 0; i < g.width; ++i) {
      ASSERT_EQ(local.cellDistance(i, j), full.cellDistance(i, j)) << "patch " << step << " cell " << i << "," << j;
      const Point2 c = g.cellCenter(i, j);
      ASSERT_EQ(local.clearance(c.x, c.y), full.clearance(c.x, c.y)) << "patch " << step << " cell " << i << "," << j;
    }
  }
}

}  // namespace

// The local update must be the full rebuild, cell for cell: patches that add obstacles, clear them (one of
// them the map's only obstacle, which changes every cell), write unknown cells and values that do not cross
// the threshold, on both unknown-cell settings.
TEST(DistanceField, LocalPatchEqualsFullRebuildOverRandomPatches) {
  for (bool unknownIsOccupied : {true, false}) {
    std::mt19937 rng(unknownIsOccupied ? 11 : 12);
    OccupancyGrid g;
    g.width = 97;
    g.height = 71;
    g.resolution = 0.05;
    g.origin = {-1.0, 2.0, 0.0};
    g.cells.assign(static_cast<std::size_t>(g.width) * g.height, kFree);
    for (auto& c : g.cells) c = (rng() % 29 == 0) ? kOccupied : ((rng() % 41 == 0) ? kUnknown : kFree);
    const DistanceFieldOptions options{unknownIsOccupied, 50};
    DistanceField local(g, options);
    const std::vector<std::int8_t> values{kFree, kFree, kOccupied, kUnknown, 10, 49, 50, 70};
    for (int step = 0; step < 150; ++step) {
      const int w = 1 + static_cast<int>(rng() % 24), h = 1 + static_cast<int>(rng() % 24);
      const int x0 = static_cast<int>(rng() % (g.width - w + 1)), y0 = static_cast<int>(rng() % (g.height - h + 1));
      const int mode = static_cast<int>(rng() % 3);  // all free, all occupied, mixed
      std::vector<std::int8_t> data(static_cast<std::size_t>(w) * h);
      for (auto& c : data) c = mode == 0 ? kFree : (mode == 1 ? kOccupied : values[rng() % values.size()]);
      ASSERT_TRUE(local.applyPatch(x0, y0, w, h, data).ok());
      expectSameField(local, DistanceField(local.grid(), options), step);
    }
    // Clear everything but one cell, then that cell: every distance changes, and stays exact.
    std::vector<std::int8_t> free(static_cast<std::size_t>(g.width) * g.height, kFree);
    free[static_cast<std::size_t>(40) * g.width + 50] = kOccupied;
    ASSERT_TRUE(local.applyPatch(0, 0, g.width, g.height, free).ok());
    expectSameField(local, DistanceField(local.grid(), options), 1000);
    ASSERT_TRUE(local.applyPatch(50, 40, 1, 1, {kFree}).ok());
    EXPECT_EQ(local.lastPatchCells(), static_cast<std::size_t>(g.width) * g.height);
    expectSameField(local, DistanceField(local.grid(), options), 1001);
    EXPECT_TRUE(std::isinf(local.cellDistance(3, 3)));
  }
}

// Locality: between walls 20 rows apart, no cell is more than 10 cells from an obstacle, so a box changes
// only a small neighbourhood; a patch that turns no cell from free to obstacle or back changes none.
TEST(DistanceField, APatchRecomputesOnlyTheRowsItCanChange) {
  std::mt19937 rng(5);
  OccupancyGrid g;
  g.width = 400;
  g.height = 400;
  g.resolution = 0.025;
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, kFree);
  for (int j = 0; j < g.height; j += 20) {
    for (int i = 0; i < g.width; ++i) g.at(i, j) = (i % 50 < 45) ? kOccupied : kFree;  // walls with doors
  }
  for (auto& c : g.cells) c = (rng() % 200 == 0) ? kOccupied : c;
  DistanceField f(g);
  ASSERT_TRUE(f.applyPatch(200, 205, 4, 4, std::vector<std::int8_t>(16, kOccupied)).ok());
  EXPECT_GE(f.lastPatchCells(), 16U);
  EXPECT_LE(f.lastPatchCells(), 40U * 40U);  // of 160 000
  ASSERT_TRUE(f.applyPatch(200, 205, 4, 4, std::vector<std::int8_t>(16, 90)).ok());
  EXPECT_EQ(f.lastPatchCells(), 0U);
  expectSameField(f, DistanceField(f.grid()), 0);
}

// A field that someone else also holds is never patched under them; one the caller alone holds is.
TEST(DistanceField, PatchFieldCopiesASharedFieldAndPatchesAnOwnedOneInPlace) {
  const OccupancyGrid g = gridFromAscii({"........", "........", "........"}, 0.1);
  auto shared = std::make_shared<const DistanceField>(g);
  std::shared_ptr<const DistanceField> field = shared;
  std::shared_ptr<DistanceField> owned;
  ASSERT_TRUE(patchField(field, owned, 2, 1, 1, 1, {kOccupied}).ok());
  EXPECT_NE(field.get(), shared.get());
  EXPECT_FALSE(shared->isObstacle(2, 1));
  EXPECT_TRUE(field->isObstacle(2, 1));
  const DistanceField* copy = field.get();
  ASSERT_TRUE(patchField(field, owned, 3, 1, 1, 1, {kOccupied}).ok());
  EXPECT_EQ(field.get(), copy);  // now the caller's own: patched in place
  EXPECT_TRUE(field->isObstacle(3, 1));
  const auto reader = field;     // a third holder: the next patch copies again
  ASSERT_TRUE(patchField(field, owned, 4, 1, 1, 1, {kOccupied}).ok());
  EXPECT_NE(field.get(), reader.get());
  EXPECT_FALSE(reader->isObstacle(4, 1));
  EXPECT_FALSE(patchField(field, owned, 7, 2, 2, 1, {kFree, kFree}).ok());  // outside: nothing changes
  EXPECT_TRUE(field->isObstacle(4, 1));
}
