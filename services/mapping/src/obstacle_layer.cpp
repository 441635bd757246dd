#include "dtrrt/mapping/obstacle_layer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "dtrrt/mapping/ray_trace.hpp"

namespace dtrrt::mapping {

const char* toString(ScanStatus status) {
  switch (status) {
    case ScanStatus::kOk:
      return "ok";
    case ScanStatus::kEmptyScan:
      return "scan has no ranges";
    case ScanStatus::kTooManyBeams:
      return "scan has more beams than max_beams";
    case ScanStatus::kBadAngles:
      return "scan angles are not finite or angle_increment is 0";
    case ScanStatus::kBeamCountMismatch:
      return "ranges count disagrees with angle_min/angle_max/angle_increment";
    case ScanStatus::kBadRangeLimits:
      return "range_min/range_max are not finite, negative or reversed";
    case ScanStatus::kPoseNotFinite:
      return "sensor pose is not finite";
    case ScanStatus::kPoseOutsideMap:
      return "sensor pose is outside the map";
  }
  return "unknown scan status";
}

ObstacleLayer::ObstacleLayer(core::OccupancyGrid static_map, LayerParams params)
    : grid_(std::move(static_map)), params_(params) {
  if (grid_.width <= 0 || grid_.height <= 0 || !(grid_.resolution > 0.0) ||
      !std::isfinite(grid_.resolution)) {
    throw std::invalid_argument("ObstacleLayer: empty grid or bad resolution");
  }
  const auto cells = static_cast<std::size_t>(grid_.width) * static_cast<std::size_t>(grid_.height);
  if (grid_.cells.size() != cells) {
    throw std::invalid_argument("ObstacleLayer: static map size != width*height");
  }
  params_.hits_to_mark = std::clamp(params_.hits_to_mark, 1, 255);
  params_.max_evidence = std::clamp(params_.max_evidence, params_.hits_to_mark, 255);
  static_obstacle_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) {
    static_obstacle_[i] = grid_.cells[i] >= params_.static_occupied_min ? 1 : 0;
  }
  markNearStatic();
  evidence_.assign(cells, 0);
  dynamic_.assign(cells, 0);
  merged_ = grid_.cells;
  for (std::size_t i = 0; i < cells; ++i) {
    if (static_obstacle_[i] != 0) {
      merged_[i] = kOccupied;
    }
  }
  hit_scan_.assign(cells, 0);
  pass_scan_.assign(cells, 0);
  changed_flag_.assign(cells, 0);
}

ScanStatus ObstacleLayer::validate(const Scan& scan, const core::Pose2& pose) const {
  if (scan.ranges.empty()) {
    return ScanStatus::kEmptyScan;
  }
  if (scan.ranges.size() > static_cast<std::size_t>(params_.max_beams)) {
    return ScanStatus::kTooManyBeams;
  }
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_max) ||
      !std::isfinite(scan.angle_increment) || scan.angle_increment == 0.0F) {
    return ScanStatus::kBadAngles;
  }
  // Drivers disagree on whether angle_max is the last beam or one past it, so allow one beam of slack.
  const double expected =
      std::round((static_cast<double>(scan.angle_max) - scan.angle_min) / scan.angle_increment) + 1.0;
  if (std::abs(expected - static_cast<double>(scan.ranges.size())) > 1.0) {
    return ScanStatus::kBeamCountMismatch;
  }
  if (!std::isfinite(scan.range_min) || !std::isfinite(scan.range_max) || scan.range_min < 0.0F ||
      !(scan.range_max > scan.range_min)) {
    return ScanStatus::kBadRangeLimits;
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) {
    return ScanStatus::kPoseNotFinite;
  }
  const CellPoint c = worldToCell(grid_, pose.x, pose.y);
  if (!grid_.inBounds(static_cast<int>(std::floor(c.u)), static_cast<int>(std::floor(c.v)))) {
    return ScanStatus::kPoseOutsideMap;
  }
  return ScanStatus::kOk;
}

ScanResult ObstacleLayer::addScan(const Scan& scan, const core::Pose2& sensor_pose) {
  ScanResult result;
  result.status = validate(scan, sensor_pose);
  if (result.status != ScanStatus::kOk) {
    return result;
  }
  ++scan_number_;
  scan_hits_.clear();
  scan_passes_.clear();
  const CellPoint origin = worldToCell(grid_, sensor_pose.x, sensor_pose.y);
  const double clear_limit = std::min<double>(scan.range_max, params_.max_clear_range);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const float r = scan.ranges[i];
    // NaN, -inf and readings below range_min say nothing reliable about free space (REP 117).
    if (std::isnan(r) || r < scan.range_min) {
      ++result.beams_skipped;
      continue;
    }
    ++result.beams_used;
    const double angle = sensor_pose.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    collectBeam(origin, angle, r, scan, clear_limit);
  }
  applyEvidence(result);
  return result;
}

void ObstacleLayer::collectBeam(const CellPoint& origin, double angle, double range, const Scan& scan,
                                double clear_limit) {
  // Nothing farther from the sensor (which is on the map) than the map's diagonal lands on the map: longer
  // beams are cut there, so that a huge range_max or reading cannot overflow the cells' int arithmetic.
  const double reach = std::hypot(grid_.width, grid_.height) * grid_.resolution;
  // +inf, or beyond range_max, is "no return": free space up to the limit, no hit.
  const bool hit = std::isfinite(range) && range <= scan.range_max && range <= reach;
  // Far returns clear but do not mark: a heading error of the pose moves them the most (Nav2's costmaps
  // mark up to obstacle_max_range, 2.5 m, for the same reason).
  const bool marks = hit && range <= params_.max_mark_range;
  const double c = std::cos(angle - grid_.origin.theta) / grid_.resolution;
  const double s = std::sin(angle - grid_.origin.theta) / grid_.resolution;
  int hit_index = -1;
  if (marks) {
    // A beam ends on the surface it hit. Nudged a hundredth of a cell into that surface, a return from a wall
    // lands in the wall's cell rather than in the free cell in front of it (which rounding would often pick,
    // marking a phantom layer along every wall).
    const double into_surface = range + 0.01 * grid_.resolution;
    const CellPoint end{origin.u + c * into_surface, origin.v + s * into_surface};
    const int cx = static_cast<int>(std::floor(end.u));
    const int cy = static_cast<int>(std::floor(end.v));
    if (grid_.inBounds(cx, cy)) {
      hit_index = indexOf(cx, cy);
      if (hit_scan_[hit_index] != scan_number_) {
        hit_scan_[hit_index] = scan_number_;
        scan_hits_.push_back(hit_index);
      }
    }
  }
  const double clear_to = std::min(hit ? std::min(range, clear_limit) : clear_limit, reach);
  const CellPoint clear_end{origin.u + c * clear_to, origin.v + s * clear_to};
  traceRay(grid_, origin, clear_end, [&](int cx, int cy) {
    const int index = indexOf(cx, cy);
    if (index == hit_index || pass_scan_[index] == scan_number_) {
      return;
    }
    pass_scan_[index] = scan_number_;
    scan_passes_.push_back(index);
  });
}

void ObstacleLayer::applyEvidence(ScanResult& result) {
  const auto hits_to_mark = static_cast<std::uint8_t>(params_.hits_to_mark);
  const auto max_evidence = static_cast<std::uint8_t>(params_.max_evidence);
  for (const int index : scan_hits_) {
    if (static_obstacle_[index] != 0 || near_static_[index] != 0) {
      continue;  // already occupied for good, or that wall seen from a pose a few centimetres off
    }
    evidence_[index] = std::min<std::uint8_t>(evidence_[index] + 1, max_evidence);
    if (evidence_[index] >= hits_to_mark && dynamic_[index] == 0) {
      setDynamic(index, true, result);
    }
  }
  for (const int index : scan_passes_) {
    // A hit in the same scan wins: a grazing beam must not cancel the beam that ends in the cell.
    if (static_obstacle_[index] != 0 || hit_scan_[index] == scan_number_) {
      continue;
    }
    if (evidence_[index] > 0) {
      --evidence_[index];
    }
    if (evidence_[index] == 0 && dynamic_[index] != 0) {
      setDynamic(index, false, result);
    }
  }
}

void ObstacleLayer::markNearStatic() {
  const int r = static_cast<int>(std::ceil(std::max(0.0, params_.static_margin_m) / grid_.resolution));
  near_static_.assign(static_obstacle_.size(), 0);
  if (r <= 0) return;
  for (int j = 0; j < grid_.height; ++j) {
    for (int i = 0; i < grid_.width; ++i) {
      if (static_obstacle_[static_cast<std::size_t>(j) * grid_.width + i] == 0) continue;
      for (int dj = -r; dj <= r; ++dj) {
        for (int di = -r; di <= r; ++di) {
          const int x = i + di, y = j + dj;
          if (x < 0 || y < 0 || x >= grid_.width || y >= grid_.height || di * di + dj * dj > r * r) continue;
          near_static_[static_cast<std::size_t>(y) * grid_.width + x] = 1;
        }
      }
    }
  }
}

void ObstacleLayer::setDynamic(int index, bool occupied, ScanResult& result) {
  dynamic_[index] = occupied ? 1 : 0;
  const std::int8_t value = (static_obstacle_[index] != 0 || occupied) ? kOccupied : grid_.cells[index];
  if (value == merged_[index]) {
    return;
  }
  merged_[index] = value;
  ++result.cells_changed;
  if (changed_flag_[index] == 0) {
    changed_flag_[index] = 1;
    changed_.push_back(index);
  }
}

std::vector<GridPatch> ObstacleLayer::takeChangedRegions(const RegionParams& params) {
  std::vector<GridPatch> patches;
  for (const CellBox& box : groupChangedCells(changed_, grid_.width, params)) {
    patches.push_back(extract(box));
  }
  for (const int index : changed_) {
    changed_flag_[index] = 0;
  }
  changed_.clear();
  return patches;
}

GridPatch ObstacleLayer::extract(const CellBox& box) const {
  GridPatch patch;
  // Clip, so that a caller's box can never read outside the grid.
  const int x0 = std::clamp(box.x, 0, grid_.width);
  const int y0 = std::clamp(box.y, 0, grid_.height);
  const int x1 = std::clamp(box.x + box.width, x0, grid_.width);
  const int y1 = std::clamp(box.y + box.height, y0, grid_.height);
  patch.box = {x0, y0, x1 - x0, y1 - y0};
  patch.data.reserve(static_cast<std::size_t>(patch.box.area()));
  for (int cy = y0; cy < y1; ++cy) {
    const auto row = merged_.begin() + indexOf(x0, cy);
    patch.data.insert(patch.data.end(), row, row + (x1 - x0));
  }
  return patch;
}

}  // namespace dtrrt::mapping
