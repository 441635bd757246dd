// The obstacle layer: laser scans folded over a static map.
//
// Rules (the "why" of the design):
// - A static occupied cell stays occupied forever. Rays never clear it, so a scan that sees through a wall
//   (a world that lacks it, a noisy beam) cannot open a path the map forbids.
// - A dynamic cell is marked only after evidence from several scans: each scan adds +1 to a cell its beams
// end
//   in and -1 to a cell its beams pass through (at most once per cell per scan, a hit winning over a pass).
//   The cell is marked at `hits_to_mark` and cleared when the evidence falls back to 0. The evidence is
//   capped at `max_evidence`, so an obstacle that has gone is cleared after at most that many scans.
// - Free space along rays only ever touches the dynamic layer; static unknown cells stay unknown.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dtrrt/core/occupancy_grid.hpp"
#include "dtrrt/core/types.hpp"
#include "dtrrt/mapping/grid_types.hpp"
#include "dtrrt/mapping/ray_trace.hpp"
#include "dtrrt/mapping/update_regions.hpp"

namespace dtrrt::mapping {

// The fields of sensor_msgs/LaserScan the layer needs. Ranges follow REP 117: NaN = invalid beam (skipped),
// +inf = no return within range_max (clears up to range_max), -inf or below range_min = invalid (skipped).
struct Scan {
  float angle_min = 0.0F;
  float angle_max = 0.0F;
  float angle_increment = 0.0F;
  float range_min = 0.0F;
  float range_max = 0.0F;
  std::vector<float> ranges;
};

struct LayerParams {
  int hits_to_mark = 3;          // consistent scans needed before a cell is marked
  int max_evidence = 5;          // cap of the per-cell evidence counter (>= hits_to_mark)
  int static_occupied_min = 65;  // a static cell with a value >= this is a static obstacle (map_server: 100)
  // A hit this close to a static obstacle is that obstacle, seen from a pose that the localization places to
  // within a few centimetres: marking it would thicken every wall by the localization's error, and close
  // doorways that the robot fits through.
  double static_margin_m = 0.06;
  double max_clear_range =
      std::numeric_limits<double>::infinity();  // metres; clearing also stops at range_max
  // Returns farther than this clear the cells in front of them but mark nothing: a localization's heading
  // error of 0.01 rad moves a return 4 cm at 4 m, more at the laser's range.
  double max_mark_range = 4.0;
  int max_beams = 16384;  // larger scans are rejected as malformed
};

enum class ScanStatus {
  kOk,
  kEmptyScan,
  kTooManyBeams,
  kBadAngles,          // non-finite angles or zero increment
  kBeamCountMismatch,  // ranges.size() disagrees with (angle_max - angle_min) / angle_increment + 1
  kBadRangeLimits,     // range_min / range_max non-finite, negative or reversed
  kPoseNotFinite,
  kPoseOutsideMap,
};

const char* toString(ScanStatus status);

struct ScanResult {
  ScanStatus status = ScanStatus::kOk;
  int beams_used = 0;
  int beams_skipped = 0;  // NaN, -inf or below range_min
  int cells_changed = 0;  // merged cells whose value changed with this scan
};

class ObstacleLayer {
 public:
  // The grid's cells are the static map. Throws std::invalid_argument when the grid is empty or its cells
  // have the wrong size: that is a programming error, since map loading validates the map before it gets
  // here.
  explicit ObstacleLayer(core::OccupancyGrid static_map, LayerParams params = {});

  // Checks the scan and pose, then folds the scan in. A rejected scan changes nothing.
  ScanResult addScan(const Scan& scan, const core::Pose2& sensor_pose);

  // The static map as given: its geometry is the published one, its cells never see a scan.
  const core::OccupancyGrid& geometry() const { return grid_; }
  // The merged map as published: static occupied, else dynamic occupied, else the static value.
  const std::vector<std::int8_t>& merged() const { return merged_; }
  std::int8_t value(int cx, int cy) const { return merged_[indexOf(cx, cy)]; }
  bool isStaticObstacle(int cx, int cy) const { return static_obstacle_[indexOf(cx, cy)] != 0; }

  bool hasChanges() const { return !changed_.empty(); }
  // The regions changed since the last call, with their current values; forgets them.
  std::vector<GridPatch> takeChangedRegions(const RegionParams& params = {});

  GridPatch extract(const CellBox& box) const;

 private:
  int indexOf(int cx, int cy) const { return cy * grid_.width + cx; }
  ScanStatus validate(const Scan& scan, const core::Pose2& pose) const;
  void collectBeam(const CellPoint& origin, double angle, double range, const Scan& scan, double clear_limit);
  void applyEvidence(ScanResult& result);
  void markNearStatic();
  void setDynamic(int index, bool occupied, ScanResult& result);

  core::OccupancyGrid grid_;  // its cells are the static map
  LayerParams params_;
  std::vector<std::uint8_t> static_obstacle_;
  std::vector<std::uint8_t> near_static_;  // within static_margin_m of a static obstacle
  std::vector<std::uint8_t> evidence_;
  std::vector<std::uint8_t> dynamic_;
  std::vector<std::int8_t> merged_;
  // Per-scan bookkeeping: the scan number a cell was last hit / passed in, so each counts once per scan.
  std::vector<std::uint32_t> hit_scan_;
  std::vector<std::uint32_t> pass_scan_;
  std::vector<int> scan_hits_;
  std::vector<int> scan_passes_;
  std::uint32_t scan_number_ = 0;
  // Cells whose merged value changed since the last takeChangedRegions().
  std::vector<std::uint8_t> changed_flag_;
  std::vector<int> changed_;
};

}  // namespace dtrrt::mapping
