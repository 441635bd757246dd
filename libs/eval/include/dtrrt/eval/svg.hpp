#pragma once
// SVG pictures like the paper's Figs. 8, 10, 12 and 14: the map, the workspace tree (blue), the state tree
// (green), the chosen trajectory (red), optionally an executed path and the lower-bound path.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/planner.hpp"
#include "dtrrt/core/types.hpp"

namespace dtrrt::eval {

/// What to draw. Pointers are non-owning and may be null (the layer is then left out).
struct SvgScene {
  const core::OccupancyGrid* grid = nullptr;     ///< occupied cells dark, unknown cells light grey
  const core::TreeView* trees = nullptr;         ///< workspace tree (blue) and state tree edges (green)
  const core::Trajectory* trajectory = nullptr;  ///< the chosen trajectory (red)
  /// The trajectories of many runs, drawn thin and translucent like the 100 runs of the paper's Figs. 8,
  /// 10, 12.
  std::vector<std::vector<core::Point2>> runPaths;
  std::vector<core::Point2> executed;        ///< an executed path (orange), e.g. from the simulator
  std::vector<core::Point2> lowerBoundPath;  ///< dashed grey
  std::optional<core::Pose2> start;          ///< square marker with a heading tick
  std::optional<core::Goal> goal;            ///< the goal disc
  double robotRadius = 0.25;                 ///< m, size of the start marker
  std::string title;                         ///< drawn at the top left and in <title>
};

struct SvgOptions {
  double pixelsPerMetre = 40.0;      ///< output size: width = map width (m) * this
  std::size_t maxTreeEdges = 20000;  ///< per tree; beyond this every k-th edge is drawn (decimation)
  double minPointSpacing = 0.05;     ///< m; tree edge polylines drop points closer than this to the last kept
};

/// The picture as text. World y goes up (the SVG is flipped). The extent is the grid's, or the bounding box
/// of everything drawn when there is no grid.
std::string renderSvg(const SvgScene& scene, const SvgOptions& options = {});

/// renderSvg into a file, replaced whole (writeFileAtomically). The error names the file and the OS error.
Expected<void> writeSvg(const std::string& path, const SvgScene& scene, const SvgOptions& options = {});

}  // namespace dtrrt::eval
