#include "dtrrt/core/workspace_index.hpp"

#include <algorithm>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop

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
  std::vector<std::pair<std::uint32_t, double>> matches;  // reused between queries
  std::vector<std::uint32_t> knnIds;
  std::vector<double> knnDist;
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

void WorkspaceIndex::within(Point2 p, double radius, std::vector<std::size_t>& ids,
                            std::size_t maxCount) const {
  const double q[2] = {p.x, p.y};
  ids.clear();
  auto& matches = impl_->matches;
  if (maxCount < 64) {
    // k nearest, then keep those inside the radius
    impl_->knnIds.resize(maxCount);
    impl_->knnDist.resize(maxCount);
    nanoflann::KNNResultSet<double, std::uint32_t> result(maxCount);
    result.init(impl_->knnIds.data(), impl_->knnDist.data());
    impl_->tree.findNeighbors(result, q, nanoflann::SearchParams());
    for (std::size_t k = 0; k < result.size(); ++k) {
      if (impl_->knnDist[k] <= radius * radius) ids.push_back(impl_->knnIds[k]);
    }
    return;
  }
  nanoflann::RadiusResultSet<double, std::uint32_t> result(radius * radius, matches);
  impl_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  std::sort(matches.begin(), matches.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  for (const auto& m : matches) {
    if (ids.size() >= maxCount) break;
    ids.push_back(m.first);
  }
}

}  // namespace dtrrt::core
