// The SVG writer: well-formed XML, the expected layers, merged map rectangles, flipped y, bounded size.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/eval/svg.hpp"

using namespace dtrrt;

namespace {

// Rough XML check: every opening tag is closed in order; comments/declarations skipped.
bool balancedTags(const std::string& xml, std::string& why) {
  std::vector<std::string> stack;
  for (std::size_t p = xml.find('<'); p != std::string::npos; p = xml.find('<', p + 1)) {
    const std::size_t e = xml.find('>', p);
    if (e == std::string::npos) return why = "unterminated tag", false;
    const std::string tag = xml.substr(p + 1, e - p - 1);
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag.find('<') != std::string::npos) return why = "'<' inside a tag", false;
    if (tag.back() == '/') continue;
    const std::string name =
        tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" \n/", 1) - (tag[0] == '/'));
    if (tag[0] != '/') {
      stack.push_back(name);
    } else if (stack.empty() || stack.back() != name) {
      return why = "mismatched </" + name + ">", false;
    } else {
      stack.pop_back();
    }
  }
  if (!stack.empty()) return why = "unclosed <" + stack.back() + ">", false;
  return true;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

core::TreeView smallTrees() {
  core::TreeView t;
  t.workspace = {{{0.5, 0.5}, -1, core::NodeType::Stop, 0}, {{1.5, 0.5}, 0, core::NodeType::Move, 1}};
  core::TreeView::StateNode root;
  root.x = {0.5, 0.5, 0, 0, 0};
  core::TreeView::StateNode child;
  child.x = {1.5, 0.6, 0, 1, 0};
  child.parent = 0;
  child.edge = {{1.0, 0.55, 0, 1, 0}, {1.5, 0.6, 0, 1, 0}};
  t.states = {root, child};
  t.root = 0;
  return t;
}

}  // namespace

TEST(Svg, WellFormedWithEveryLayer) {
  const auto grid = core::gridFromAscii({"....", ".##.", ".##.", "...?"}, 0.5);
  const core::TreeView trees = smallTrees();
  core::Trajectory traj;
  traj.points = {{0, 0.5, 0.5, 0, 0, 0}, {1, 1.5, 0.6, 0, 1, 0}};
  eval::SvgScene scene;
  scene.grid = &grid;
  scene.trees = &trees;
  scene.trajectory = &traj;
  scene.executed = {{0.5, 0.5}, {1.0, 1.0}};
  scene.runPaths = {{{0.5, 0.5}, {1.0, 0.5}}, {{0.5, 0.5}, {0.5, 1.0}}};
  scene.lowerBoundPath = {{0.5, 0.5}, {1.9, 1.9}};
  scene.start = core::Pose2{0.5, 0.5, 0.0};
  scene.goal = core::Goal{1.75, 1.75, 0.2};
  scene.title = "a <test> & more";
  const std::string svg = eval::renderSvg(scene);
  std::string why;
  EXPECT_TRUE(balancedTags(svg, why)) << why;
  for (const char* id : {"map-occupied", "map-unknown", "workspace-tree", "state-tree", "trajectory",
                         "executed", "lower-bound", "markers", "runs"}) {
    EXPECT_NE(svg.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  EXPECT_NE(svg.find("a &lt;test&gt; &amp; more"), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 2 2\""), std::string::npos);
  // The 2x2 block is one rectangle; its top edge y = 1.5 m becomes 0.5 in the flipped frame.
  EXPECT_NE(svg.find("<rect x=\"0.5\" y=\"0.5\" width=\"1\" height=\"1\"/>"), std::string::npos) << svg;
  // The unknown cell (bottom right) lands at the bottom of the picture.
  EXPECT_NE(svg.find("<rect x=\"1.5\" y=\"1.5\" width=\"0.5\" height=\"0.5\"/>"), std::string::npos);
  // Workspace edge from (0.5, 0.5) to (1.5, 0.5): y flipped to 1.5.
  EXPECT_NE(svg.find("M0.5 1.5L1.5 1.5"), std::string::npos);
}

TEST(Svg, LeavesOutMissingLayersAndUsesTheBoundingBoxWithoutAMap) {
  core::Trajectory traj;
  traj.points = {{0, 0.0, 0.0, 0, 0, 0}, {1, 3.0, 1.0, 0, 1, 0}};
  eval::SvgScene scene;
  scene.trajectory = &traj;
  const std::string svg = eval::renderSvg(scene);
  std::string why;
  EXPECT_TRUE(balancedTags(svg, why)) << why;
  EXPECT_EQ(svg.find("workspace-tree"), std::string::npos);
  EXPECT_EQ(svg.find("map-occupied"), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 4 2\""), std::string::npos);  // 3 x 1 plus 0.5 m on each side
}

TEST(Svg, DecimatesLargeTrees) {
  core::TreeView t;
  t.states.resize(50000);
  for (std::size_t k = 0; k < t.states.size(); ++k) {
    auto& n = t.states[k];
    n.x = {static_cast<double>(k % 100) * 0.1, static_cast<double>(k / 100) * 0.01, 0, 0, 0};
    n.parent = k == 0 ? -1 : static_cast<int>(k - 1);
    for (int s = 0; s < 10; ++s) n.edge.push_back({n.x.x + 0.01 * s, n.x.y, 0, 0, 0});
  }
  eval::SvgScene scene;
  scene.trees = &t;
  eval::SvgOptions options;
  options.maxTreeEdges = 1000;
  const std::string svg = eval::renderSvg(scene, options);
  EXPECT_LT(svg.size(), 200'000U);
  EXPECT_LE(count(svg, "M"), 1001U + 10U);
}

TEST(Svg, WriteReportsAnUnwritablePath) {
  eval::SvgScene scene;
  const auto failed = eval::writeSvg("/nonexistent-dir/x/y.svg", scene);
  EXPECT_FALSE(failed.ok());
  EXPECT_NE(failed.error().find("/nonexistent-dir/x/y.svg"), std::string::npos);
  const auto path = std::filesystem::temp_directory_path() / "dtrrt_eval_test_write.svg";
  EXPECT_TRUE(eval::writeSvg(path.string(), scene).ok());
  EXPECT_GT(std::filesystem::file_size(path), 100U);
  std::filesystem::remove(path);
}
