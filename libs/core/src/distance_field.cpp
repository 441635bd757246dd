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
  const Box all{0, 0, width_, height_};
  (void)transformWindow(all, all);
}

bool DistanceField::transformWindow(const Box& window, const Box& out) {
  const int ww = window.x1 - window.x0, wh = window.y1 - window.y0;
  // Columns: rows to the nearest obstacle below, then above, in two sweeps along rows (cache-friendly on a
  // row-major grid). For 0/inf input this is exactly the 1-D transform of the columns.
  constexpr int kNone = std::numeric_limits<int>::max() / 4;
  std::vector<int> nearest(static_cast<std::size_t>(ww) * wh), run(ww, kNone);
  for (int j = 0; j < wh; ++j) {
    int* row = nearest.data() + static_cast<std::size_t>(j) * ww;
    for (int i = 0; i < ww; ++i) {
      run[i] = isObstacle(window.x0 + i, window.y0 + j) ? 0 : std::min(kNone, run[i] + 1);
      row[i] = run[i];
    }
  }
  std::fill(run.begin(), run.end(), kNone);
  for (int j = wh - 1; j >= 0; --j) {
    int* row = nearest.data() + static_cast<std::size_t>(j) * ww;
    for (int i = 0; i < ww; ++i) {
      run[i] = row[i] == 0 ? 0 : std::min(kNone, run[i] + 1);
      row[i] = std::min(row[i], run[i]);
    }
  }
  // Rows: the lower envelope over the window's columns, stored for the columns of `out`. A window found too
  // small is simply computed again, larger, over the same cells.
  std::vector<double> f(ww), d(ww), z(ww + 1);
  std::vector<int> v(ww);
  const double res = grid_.resolution;
  const int oh = out.y1 - out.y0;
  const double margin = res * std::sqrt(2.0);
  bool complete = true;
  for (int r = 0; r < oh; ++r) {
    const int j = out.y0 + r;
    const int* row = nearest.data() + static_cast<std::size_t>(j - window.y0) * ww;
    for (int i = 0; i < ww; ++i) f[i] = row[i] >= kNone ? kFar : static_cast<double>(row[i]) * row[i];
    distanceTransform1d(f.data(), ww, d.data(), v.data(), z.data());
    const int borderRows = std::min(j, height_ - 1 - j);
    for (int i = out.x0; i < out.x1; ++i) {
      const double s2 = d[i - window.x0];
      // An obstacle outside the window is at least this far (cells) from (i, j); the window's sides at the
      // map's border have nothing beyond them.
      double outside = kFar;
      if (window.x0 > 0) outside = std::min(outside, static_cast<double>(i - window.x0 + 1));
      if (window.x1 < width_) outside = std::min(outside, static_cast<double>(window.x1 - i));
      if (window.y0 > 0) outside = std::min(outside, static_cast<double>(j - window.y0 + 1));
      if (window.y1 < height_) outside = std::min(outside, static_cast<double>(window.y1 - j));
      if (outside < kFar && s2 > outside * outside) complete = false;
      const double dm = s2 >= kFar * 0.5 ? 1e9 : std::sqrt(s2) * res;
      const std::size_t k = static_cast<std::size_t>(j) * width_ + i;
      dist_[k] = static_cast<float>(dm);
      // The map border is a wall too: a disc must not leave the map.
      const double border = std::min({i, width_ - 1 - i, borderRows}) * res;
      clear_[k] = static_cast<float>(std::max(0.0, std::min(dm - margin, border)));
    }
  }
  return complete;
}

// Every cell whose distance can change has an old distance at least its distance to the changed cells (its
// old or its new nearest obstacle is one of them). Along a straight line towards the changed box that margin
// only grows (both distances are 1-Lipschitz), so the set is found by pushing each side of a box outwards
// while the line just beyond it holds such a cell; 1.5 cells of slack cover the grid's rounding.
DistanceField::Box DistanceField::affectedBox(const Box& changed) const {
  const double invRes = 1.0 / grid_.resolution;
  auto affected = [&](int i, int j) {
    const double dx = std::max({changed.x0 - i, 0, i - (changed.x1 - 1)});
    const double dy = std::max({changed.y0 - j, 0, j - (changed.y1 - 1)});
    const double reach = dist_[static_cast<std::size_t>(j) * width_ + i] * invRes + 1.5;
    return dx * dx + dy * dy <= reach * reach;
  };
  Box b = changed;
  for (bool grew = true; grew;) {
    grew = false;
    auto lineAffected = [&](int i0, int i1, int j0, int j1) {  // inclusive ranges, clipped
      for (int j = std::max(j0, 0); j <= std::min(j1, height_ - 1); ++j) {
        for (int i = std::max(i0, 0); i <= std::min(i1, width_ - 1); ++i) {
          if (affected(i, j)) return true;
        }
      }
      return false;
    };
    if (b.x0 > 0 && lineAffected(b.x0 - 1, b.x0 - 1, b.y0 - 1, b.y1)) --b.x0, grew = true;
    if (b.x1 < width_ && lineAffected(b.x1, b.x1, b.y0 - 1, b.y1)) ++b.x1, grew = true;
    if (b.y0 > 0 && lineAffected(b.x0 - 1, b.x1, b.y0 - 1, b.y0 - 1)) --b.y0, grew = true;
    if (b.y1 < height_ && lineAffected(b.x0 - 1, b.x1, b.y1, b.y1)) ++b.y1, grew = true;
  }
  return b;
}

Expected<void> DistanceField::applyPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) {
  lastPatchCells_ = 0;
  // The cells that turn from free to obstacle or back; other value changes (50 -> 60, 0 -> 10) leave the
  // field as it is.
  Box changed{width_, height_, -1, -1};
  if (x0 >= 0 && y0 >= 0 && w > 0 && h > 0 && static_cast<std::size_t>(w) * h == data.size() &&
      std::int64_t{x0} + w <= width_ && std::int64_t{y0} + h <= height_) {
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const std::int8_t now = data[static_cast<std::size_t>(r) * w + c];
        const bool nowObstacle = now < 0 ? options_.unknownIsOccupied : now >= options_.occupiedThreshold;
        if (nowObstacle == isObstacle(x0 + c, y0 + r)) continue;
        changed = {std::min(changed.x0, x0 + c), std::min(changed.y0, y0 + r), std::max(changed.x1, x0 + c + 1),
                   std::max(changed.y1, y0 + r + 1)};
      }
    }
  }
  // The affected box comes from the old distances, so before the grid changes.
  const bool anyChanged = changed.x1 > changed.x0;
  const Box out = anyChanged ? affectedBox(changed) : Box{0, 0, 0, 0};
  if (auto patched = grid_.applyPatch(x0, y0, w, h, data); !patched) return patched;
  if (!anyChanged) return {};
  // The window: the affected box and a margin of its largest old distance, doubled until every cell's
  // nearest obstacle provably lies inside (a cleared cell can be farther from everything than before).
  float far = 0.0F;
  for (int j = out.y0; j < out.y1; ++j) {
    for (int i = out.x0; i < out.x1; ++i) far = std::max(far, dist_[static_cast<std::size_t>(j) * width_ + i]);
  }
  int margin = static_cast<int>(std::ceil(std::min(far * invRes_, 1e7)) + 2);
  for (;;) {
    const Box window{std::max(0, out.x0 - margin), std::max(0, out.y0 - margin),
                     std::min(width_, out.x1 + margin), std::min(height_, out.y1 + margin)};
    if (transformWindow(window, out)) break;
    margin *= 2;
  }
  lastPatchCells_ = static_cast<std::size_t>(out.x1 - out.x0) * (out.y1 - out.y0);
  return {};
}

Expected<void> patchField(std::shared_ptr<const DistanceField>& field, std::shared_ptr<DistanceField>& owned,
                          int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) {
  if (!field) return Error{"no map to patch"};
  const bool inPlace = owned && owned == field && field.use_count() == 2;
  std::shared_ptr<DistanceField> target = inPlace ? owned : std::make_shared<DistanceField>(*field);
  if (auto err = target->applyPatch(x0, y0, w, h, data); !err) return err;
  owned = target;
  field = std::move(target);
  return {};
}

double DistanceField::cellDistance(int i, int j) const {
  if (i < 0 || j < 0 || i >= width_ || j >= height_) return 0.0;
  const float d = dist_[static_cast<std::size_t>(j) * width_ + i];
  return d >= 1e8F ? std::numeric_limits<double>::infinity() : d;
}

}  // namespace dtrrt::core
