#pragma once
// Independent checks of planner output for the tests: they re-derive everything from the plain tree view and
// the occupancy grid, sharing no code with the planner's own checks.
#include <string>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/planner.hpp"

namespace dtrrt::test {

/// Exact test: does the disc (cx, cy, r) overlap an occupied (or unknown, if so chosen) cell or leave the
/// map?
bool discCollidesExact(const core::OccupancyGrid& grid, double cx, double cy, double r,
                       bool unknownIsOccupied = true);

/// Empty when `to` follows from `from` in one control cycle with accelerations within the limits and the
/// velocities within bounds; the pose is re-integrated with RK4 substeps of the continuous dynamics.
std::string checkStep(const core::State& from, const core::State& to, const core::RobotLimits& limits,
                      double dt);

/// Disc swept along from -> states, sampled every `step` metres (finer than the planner's cycles).
bool sweptCollidesExact(const core::OccupancyGrid& grid, const core::State& from,
                        const std::vector<core::State>& states, double r, double step = 0.01);

/// Braking at the limits from s (own simulation) stays clear.
bool canStopExact(const core::OccupancyGrid& grid, const core::State& s, const core::RobotLimits& limits,
                  double dt);

struct TreeCheckOptions {
  bool collisions = true;
  double extendRadius = -1.0;  ///< check |workspace node - its state| <= E_r when >= 0
};

/// Every edge continuous with its parent's end state, dynamically admissible (replayed), costs consistent,
/// collision-free at a fine step, every node able to stop safely, workspace tree a tree rooted at the root's
/// node.
std::string checkTree(const core::TreeView& view, const core::OccupancyGrid& grid,
                      const core::RobotLimits& limits, double dt, const TreeCheckOptions& options = {});

/// Same for a trajectory (consecutive points one cycle apart).
std::string checkTrajectory(const core::Trajectory& t, const core::OccupancyGrid& grid,
                            const core::RobotLimits& limits, double dt);

}  // namespace dtrrt::test
