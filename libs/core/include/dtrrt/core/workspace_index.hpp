#pragma once
// Nearest-neighbour seam over 2-D points: nanoflann's dynamic k-d tree (incremental adds, lazy removal).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "dtrrt/core/types.hpp"

namespace dtrrt::core {

class WorkspaceIndex {
 public:
  WorkspaceIndex();
  ~WorkspaceIndex();
  WorkspaceIndex(const WorkspaceIndex&) = delete;
  WorkspaceIndex& operator=(const WorkspaceIndex&) = delete;

  /// Adds a point; its id is the number of points added before it (0, 1, 2 ...).
  std::size_t add(Point2 p);
  void remove(std::size_t id);
  void clear();
  std::size_t size() const { return points_.size(); }
  /// Nearest live point; returns false when empty.
  bool nearest(Point2 p, std::size_t& id) const;
  /// Live points within radius (Euclidean), sorted by distance, at most maxCount of them (the nearest).
  void within(Point2 p, double radius, std::vector<std::size_t>& ids, std::size_t maxCount = SIZE_MAX) const;

 private:
  struct Impl;
  std::vector<Point2> points_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dtrrt::core
