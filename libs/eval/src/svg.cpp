#include "dtrrt/eval/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "dtrrt/atomic_file.hpp"

namespace dtrrt::eval {
namespace {

using core::Point2;

struct Frame {
  double minX = 0, minY = 0, maxX = 1, maxY = 1;
  double width() const { return maxX - minX; }
  double height() const { return maxY - minY; }
};

/// Text builder: numbers to the millimetre, world coordinates flipped into the SVG frame.
class Out {
 public:
  explicit Out(const Frame& f) : f_(f) {}
  Out& raw(const std::string& s) {
    text_ += s;
    return *this;
  }
  Out& num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    std::string s = buf;
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    text_ += s == "-0" ? "0" : s;
    return *this;
  }
  Out& x(double wx) { return num(wx - f_.minX); }
  Out& y(double wy) { return num(f_.maxY - wy); }
  Out& point(Point2 p) { return x(p.x).raw(" ").y(p.y); }
  Out& moveTo(Point2 p) { return raw("M").point(p); }
  Out& lineTo(Point2 p) { return raw("L").point(p); }
  std::string take() { return std::move(text_); }

 private:
  const Frame& f_;
  std::string text_;
};

std::string escapeXml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

class Bounds {
 public:
  void add(Point2 p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    if (!any_) f_ = {p.x, p.y, p.x, p.y};
    any_ = true;
    f_.minX = std::min(f_.minX, p.x), f_.maxX = std::max(f_.maxX, p.x);
    f_.minY = std::min(f_.minY, p.y), f_.maxY = std::max(f_.maxY, p.y);
  }
  Frame padded(double pad) const { return {f_.minX - pad, f_.minY - pad, f_.maxX + pad, f_.maxY + pad}; }

 private:
  Frame f_;
  bool any_ = false;
};

Frame frameOf(const SvgScene& s) {
  if (s.grid != nullptr && s.grid->valid()) {
    const auto& g = *s.grid;
    return {g.origin.x, g.origin.y, g.origin.x + g.width * g.resolution,
            g.origin.y + g.height * g.resolution};
  }
  Bounds b;
  if (s.trees != nullptr) {
    for (const auto& n : s.trees->workspace) b.add(n.q);
    for (const auto& n : s.trees->states) b.add({n.x.x, n.x.y});
  }
  if (s.trajectory != nullptr) {
    for (const auto& p : s.trajectory->points) b.add({p.x, p.y});
  }
  for (const auto& p : s.executed) b.add(p);
  for (const auto& path : s.runPaths) {
    for (const auto& p : path) b.add(p);
  }
  for (const auto& p : s.lowerBoundPath) b.add(p);
  if (s.start) b.add({s.start->x, s.start->y});
  if (s.goal) {
    b.add({s.goal->x - s.goal->radius, s.goal->y - s.goal->radius});
    b.add({s.goal->x + s.goal->radius, s.goal->y + s.goal->radius});
  }
  return b.padded(0.5);
}

// Cells of one kind as rectangles: horizontal runs, merged with identical runs of the rows above.
void drawCells(Out& out, const core::OccupancyGrid& g, bool unknown, const char* id, const char* fill) {
  struct Rect {
    int x0, x1, j0, j1;
  };
  std::vector<Rect> rects;
  std::map<std::pair<int, int>, std::size_t> active, next;
  for (int j = 0; j < g.height; ++j) {
    const auto isKind = [&](int i) { return unknown ? g.at(i, j) < 0 : g.at(i, j) >= 50; };
    next.clear();
    for (int i = 0; i < g.width;) {
      if (!isKind(i)) {
        ++i;
        continue;
      }
      int e = i;
      while (e < g.width && isKind(e)) ++e;
      const auto it = active.find({i, e});
      std::size_t k = it != active.end() ? it->second : rects.size();
      if (it == active.end()) rects.push_back({i, e, j, j});
      rects[k].j1 = j;
      next[{i, e}] = k;
      i = e;
    }
    std::swap(active, next);
  }
  out.raw("<g id=\"").raw(id).raw("\" fill=\"").raw(fill).raw("\" stroke=\"none\">\n");
  const double r = g.resolution;
  for (const Rect& rc : rects) {
    out.raw("<rect x=\"").x(g.origin.x + rc.x0 * r).raw("\" y=\"").y(g.origin.y + (rc.j1 + 1) * r);
    out.raw("\" width=\"").num((rc.x1 - rc.x0) * r).raw("\" height=\"").num((rc.j1 - rc.j0 + 1) * r);
    out.raw("\"/>\n");
  }
  out.raw("</g>\n");
}

std::size_t strideFor(std::size_t n, std::size_t maxEdges) {
  return maxEdges == 0 ? n + 1 : std::max<std::size_t>(1, (n + maxEdges - 1) / maxEdges);
}

void drawWorkspaceTree(Out& out, const core::TreeView& t, const SvgOptions& o) {
  out.raw("<path id=\"workspace-tree\" fill=\"none\" stroke=\"#2060ff\" stroke-width=\"0.015\" d=\"");
  const std::size_t stride = strideFor(t.workspace.size(), o.maxTreeEdges);
  for (std::size_t k = 0; k < t.workspace.size(); k += stride) {
    const auto& n = t.workspace[k];
    if (n.parent < 0 || n.parent >= static_cast<int>(t.workspace.size())) continue;
    out.moveTo(t.workspace[n.parent].q).lineTo(n.q);
  }
  out.raw("\"/>\n");
}

void drawStateTree(Out& out, const core::TreeView& t, const SvgOptions& o) {
  out.raw("<path id=\"state-tree\" fill=\"none\" stroke=\"#10a030\" stroke-width=\"0.015\" d=\"");
  const std::size_t stride = strideFor(t.states.size(), o.maxTreeEdges);
  for (std::size_t k = 0; k < t.states.size(); k += stride) {
    const auto& n = t.states[k];
    if (n.parent < 0 || n.parent >= static_cast<int>(t.states.size())) continue;
    Point2 last{t.states[n.parent].x.x, t.states[n.parent].x.y};
    out.moveTo(last);
    for (std::size_t s = 0; s < n.edge.size(); ++s) {
      const Point2 p{n.edge[s].x, n.edge[s].y};
      const bool isEnd = s + 1 == n.edge.size();
      if (!isEnd && std::hypot(p.x - last.x, p.y - last.y) < o.minPointSpacing) continue;
      out.lineTo(p);
      last = p;
    }
  }
  out.raw("\"/>\n");
}

void drawPolyline(Out& out, const char* id, const std::vector<Point2>& pts, const char* style) {
  if (pts.size() < 2) return;
  out.raw("<path id=\"").raw(id).raw("\" fill=\"none\" ").raw(style).raw(" d=\"");
  out.moveTo(pts.front());
  for (std::size_t k = 1; k < pts.size(); ++k) out.lineTo(pts[k]);
  out.raw("\"/>\n");
}

void drawRunPaths(Out& out, const std::vector<std::vector<Point2>>& paths) {
  if (paths.empty()) return;
  out.raw(
      "<path id=\"runs\" fill=\"none\" stroke=\"#e00000\" stroke-opacity=\"0.35\" stroke-width=\"0.02\" "
      "d=\"");
  for (const auto& path : paths) {
    if (path.size() < 2) continue;
    out.moveTo(path.front());
    for (std::size_t k = 1; k < path.size(); ++k) out.lineTo(path[k]);
  }
  out.raw("\"/>\n");
}

void drawMarkers(Out& out, const SvgScene& s) {
  out.raw("<g id=\"markers\">\n");
  if (s.start) {
    const double r = std::max(s.robotRadius, 0.05);
    out.raw("<rect fill=\"none\" stroke=\"black\" stroke-width=\"0.04\" x=\"").x(s.start->x - r);
    out.raw("\" y=\"").y(s.start->y + r).raw("\" width=\"").num(2 * r).raw("\" height=\"").num(2 * r);
    out.raw("\"/>\n<line stroke=\"black\" stroke-width=\"0.04\" x1=\"").x(s.start->x).raw("\" y1=\"");
    out.y(s.start->y).raw("\" x2=\"").x(s.start->x + 2 * r * std::cos(s.start->theta)).raw("\" y2=\"");
    out.y(s.start->y + 2 * r * std::sin(s.start->theta)).raw("\"/>\n");
  }
  if (s.goal) {
    out.raw("<circle fill=\"none\" stroke=\"black\" stroke-width=\"0.04\" cx=\"").x(s.goal->x);
    out.raw("\" cy=\"").y(s.goal->y).raw("\" r=\"").num(s.goal->radius).raw("\"/>\n");
  }
  out.raw("</g>\n");
}

void drawHeader(Out& out, const Frame& f, const SvgScene& s, const SvgOptions& o) {
  out.raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"");
  out.num(std::round(f.width() * o.pixelsPerMetre)).raw("\" height=\"");
  out.num(std::round(f.height() * o.pixelsPerMetre)).raw("\" viewBox=\"0 0 ").num(f.width()).raw(" ");
  out.num(f.height()).raw("\">\n<title>").raw(escapeXml(s.title)).raw("</title>\n");
  out.raw("<rect id=\"background\" x=\"0\" y=\"0\" width=\"").num(f.width()).raw("\" height=\"");
  out.num(f.height()).raw("\" fill=\"white\" stroke=\"#808080\" stroke-width=\"0.02\"/>\n");
}

}  // namespace

std::string renderSvg(const SvgScene& s, const SvgOptions& o) {
  const Frame f = frameOf(s);
  Out out(f);
  drawHeader(out, f, s, o);
  if (s.grid != nullptr && s.grid->valid()) {
    drawCells(out, *s.grid, true, "map-unknown", "#d0d0d0");
    drawCells(out, *s.grid, false, "map-occupied", "#202020");
  }
  if (s.trees != nullptr) {
    drawWorkspaceTree(out, *s.trees, o);
    drawStateTree(out, *s.trees, o);
  }
  drawRunPaths(out, s.runPaths);
  drawPolyline(out, "lower-bound", s.lowerBoundPath,
               "stroke=\"#707070\" stroke-width=\"0.04\" stroke-dasharray=\"0.15 0.1\"");
  drawPolyline(out, "executed", s.executed, "stroke=\"#ff9900\" stroke-width=\"0.05\"");
  if (s.trajectory != nullptr) {
    std::vector<Point2> pts;
    for (const auto& p : s.trajectory->points) pts.push_back({p.x, p.y});
    drawPolyline(out, "trajectory", pts, "stroke=\"#e00000\" stroke-width=\"0.06\"");
  }
  drawMarkers(out, s);
  if (!s.title.empty()) {
    out.raw("<text x=\"0.2\" y=\"0.5\" font-size=\"0.4\" font-family=\"sans-serif\">");
    out.raw(escapeXml(s.title)).raw("</text>\n");
  }
  out.raw("</svg>\n");
  return out.take();
}

Expected<void> writeSvg(const std::string& path, const SvgScene& scene, const SvgOptions& options) {
  return writeFileAtomically(path, renderSvg(scene, options));
}

}  // namespace dtrrt::eval
