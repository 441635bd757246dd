#include "dtrrt/core/workspace_index.hpp"

#include <nanoflann.hpp>

namespace dtrrt::core {
namespace {

struct Cloud {
  const std::vector<Point2>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return dim == 0 ? (*points)[i].x : (*points)[i].y;
  }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox& /*bb*/) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 2,
                                                        std::uint32_t>;

}  // namespace

struct WorkspaceIndex::Impl {
  Cloud cloud;
  Tree tree;
  explicit Impl(const std::vector<Point2>* pts)
      : cloud{pts}, tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16), 1U << 24) {}
};

WorkspaceIndex::WorkspaceIndex() : impl_(std::make_unique<Impl>(&points_)) {}
WorkspaceIndex::~WorkspaceIndex() = default;

std::size_t WorkspaceIndex::add(Point2 p) {
  points_.push_back(p);
  const auto id = static_cast<std::uint32_t>(points_.size() - 1);
  impl_->tree.addPoints(id, id);
  return id;
}

void WorkspaceIndex::remove(std::size_t id) {
  impl_->tree.removePoint(id);
}

void WorkspaceIndex::clear() {
  impl_.reset();
  points_.clear();
  impl_ = std::make_unique<Impl>(&points_);
}

bool WorkspaceIndex::nearest(Point2 p, std::size_t& id) const {
  std::uint32_t idx = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, std::uint32_t> result(1);
  result.init(&idx, &d2);
  const double q[2] = {p.x, p.y};
  impl_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  if (result.size() == 0) return false;
  id = idx;
  return true;
}

void WorkspaceIndex::within(Point2 p, double radius, std::vector<std::size_t>& ids) const {
  std::vector<std::pair<std::uint32_t, double>> matches;
  nanoflann::RadiusResultSet<double, std::uint32_t> result(radius * radius, matches);
  const double q[2] = {p.x, p.y};
  impl_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  std::sort(matches.begin(), matches.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  ids.clear();
  for (const auto& m : matches) ids.push_back(m.first);
}

}  // namespace dtrrt::core
