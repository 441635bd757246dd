#include "dtrrt/core/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dtrrt::core {
namespace {
constexpr double kHuge = 1e30;
constexpr double kFar = 1e12;  // squared cells: "no obstacle", still exact in the envelope arithmetic
}  // namespace

// Lower envelope of parabolas (Felzenszwalb & Huttenlocher 2012), squared distances, unit spacing.
void distanceTransform1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kHuge;
  z[1] = kHuge;
  for (int q = 1; q < n; ++q) {
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // z[0] = -huge, so k never goes below 0
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kHuge;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<double>(q)) ++k;
    const double dq = static_cast<double>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

DistanceField::DistanceField(const OccupancyGrid& grid, DistanceFieldOptions options) : options_(options) {
  rebuild(grid);
}

bool DistanceField::isObstacle(int i, int j) const {
  const std::int8_t c = grid_.at(i, j);
  if (c < 0) return options_.unknownIsOccupied;
  return c >= options_.occupiedThreshold;
}

void DistanceField::rebuild(const OccupancyGrid& grid) {
  if (&grid != &grid_) grid_ = grid;
  width_ = grid_.valid() ? grid_.width : 0;
  height_ = grid_.valid() ? grid_.height : 0;
  ox_ = grid_.origin.x;
  oy_ = grid_.origin.y;
  invRes_ = 1.0 / grid_.resolution;
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  dist_.assign(n, 0.0F);
  clear_.assign(n, 0.0F);
  if (n == 0) return;
  // Squared distances in cells: columns first, then rows.
  const int m = std::max(width_, height_);
  std::vector<double> f(m), d(m), z(m + 1);
  std::vector<int> v(m);
  std::vector<double> sq(n);
  for (int j = 0; j < height_; ++j) {
    for (int i = 0; i < width_; ++i)
      sq[static_cast<std::size_t>(j) * width_ + i] = isObstacle(i, j) ? 0.0 : kFar;
  }
  for (int i = 0; i < width_; ++i) {
    for (int j = 0; j < height_; ++j) f[j] = sq[static_cast<std::size_t>(j) * width_ + i];
    distanceTransform1d(f.data(), height_, d.data(), v.data(), z.data());
    for (int j = 0; j < height_; ++j) sq[static_cast<std::size_t>(j) * width_ + i] = d[j];
  }
  for (int j = 0; j < height_; ++j) {
    double* row = sq.data() + static_cast<std::size_t>(j) * width_;
    std::copy(row, row + width_, f.begin());
    distanceTransform1d(f.data(), width_, row, v.data(), z.data());
  }
  const double res = grid_.resolution;
  const double margin = res * std::sqrt(2.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double dm = sq[k] >= kFar * 0.5 ? 1e9 : std::sqrt(sq[k]) * res;
    dist_[k] = static_cast<float>(dm);
    // The map border is a wall too: a disc must not leave the map.
    const int i = static_cast<int>(k % width_), j = static_cast<int>(k / width_);
    const double border = std::min({i, width_ - 1 - i, j, height_ - 1 - j}) * res;
    clear_[k] = static_cast<float>(std::max(0.0, std::min(dm - margin, border)));
  }
}

Expected<void> DistanceField::applyPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) {
  auto patched = grid_.applyPatch(x0, y0, w, h, data);
  if (patched) rebuild(grid_);
  return patched;
}

double DistanceField::cellDistance(int i, int j) const {
  if (i < 0 || j < 0 || i >= width_ || j >= height_) return 0.0;
  const float d = dist_[static_cast<std::size_t>(j) * width_ + i];
  return d >= 1e8F ? std::numeric_limits<double>::infinity() : d;
}

}  // namespace dtrrt::core
