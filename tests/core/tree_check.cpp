#include "tree_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dtrrt::test {
using namespace dtrrt::core;

bool discCollidesExact(const OccupancyGrid& g, double cx, double cy, double r, bool unknownIsOccupied) {
  const double res = g.resolution;
  if (cx - r < g.origin.x || cy - r < g.origin.y || cx + r > g.origin.x + g.width * res ||
      cy + r > g.origin.y + g.height * res) {
    return true;
  }
  const int i0 = static_cast<int>(std::floor((cx - r - g.origin.x) / res));
  const int i1 = static_cast<int>(std::floor((cx + r - g.origin.x) / res));
  const int j0 = static_cast<int>(std::floor((cy - r - g.origin.y) / res));
  const int j1 = static_cast<int>(std::floor((cy + r - g.origin.y) / res));
  for (int j = std::max(0, j0); j <= std::min(g.height - 1, j1); ++j) {
    for (int i = std::max(0, i0); i <= std::min(g.width - 1, i1); ++i) {
      const int c = g.at(i, j);
      if (!(c >= 50 || (c < 0 && unknownIsOccupied))) continue;
      const double x0 = g.origin.x + i * res, y0 = g.origin.y + j * res;
      const double dx = std::max({x0 - cx, 0.0, cx - (x0 + res)});
      const double dy = std::max({y0 - cy, 0.0, cy - (y0 + res)});
      if (dx * dx + dy * dy < r * r) return true;
    }
  }
  return false;
}

namespace {

// Continuous dynamics of eq. 1 with constant accelerations, RK4.
void rk4(State& s, double u1, double u2, double dt, int substeps) {
  const double h = dt / substeps;
  auto f = [&](const State& x, double k[3]) {
    k[0] = x.v * std::cos(x.theta);
    k[1] = x.v * std::sin(x.theta);
    k[2] = x.omega;
  };
  for (int n = 0; n < substeps; ++n) {
    double k1[3], k2[3], k3[3], k4[3];
    State a = s;
    f(a, k1);
    State b = s;
    b.x += 0.5 * h * k1[0];
    b.y += 0.5 * h * k1[1];
    b.theta += 0.5 * h * k1[2];
    b.v += 0.5 * h * u1;
    b.omega += 0.5 * h * u2;
    f(b, k2);
    State c = s;
    c.x += 0.5 * h * k2[0];
    c.y += 0.5 * h * k2[1];
    c.theta += 0.5 * h * k2[2];
    c.v += 0.5 * h * u1;
    c.omega += 0.5 * h * u2;
    f(c, k3);
    State d = s;
    d.x += h * k3[0];
    d.y += h * k3[1];
    d.theta += h * k3[2];
    d.v += h * u1;
    d.omega += h * u2;
    f(d, k4);
    s.x += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    s.y += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    s.theta += h / 6.0 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
    s.v += h * u1;
    s.omega += h * u2;
  }
}

double angleDiff(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * M_PI));
}

}  // namespace

std::string checkStep(const State& from, const State& to, const RobotLimits& l, double dt) {
  std::ostringstream err;
  const double eps = 1e-9;
  const double u1 = (to.v - from.v) / dt, u2 = (to.omega - from.omega) / dt;
  if (std::abs(u1) > l.maxAccel + eps) err << "linear acceleration " << u1 << " > " << l.maxAccel << "; ";
  if (std::abs(u2) > l.maxAlpha + eps) err << "angular acceleration " << u2 << " > " << l.maxAlpha << "; ";
  if (to.v < -eps || to.v > l.maxV + eps) err << "v " << to.v << " out of [0, v_max]; ";
  if (std::abs(to.omega) > l.maxOmega + eps) err << "omega " << to.omega << " out of bounds; ";
  State s = from;
  rk4(s, u1, u2, dt, 16);
  if (std::hypot(s.x - to.x, s.y - to.y) > 1e-4 || angleDiff(s.theta, to.theta) > 1e-6) {
    err << "pose does not follow the dynamics (replay off by " << std::hypot(s.x - to.x, s.y - to.y)
        << " m); ";
  }
  return err.str();
}

bool sweptCollidesExact(const OccupancyGrid& g, const State& from, const std::vector<State>& states, double r,
                        double step) {
  if (discCollidesExact(g, from.x, from.y, r)) return true;
  State prev = from;
  for (const State& s : states) {
    const double len = std::hypot(s.x - prev.x, s.y - prev.y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int k = 1; k <= n; ++k) {
      const double a = static_cast<double>(k) / n;
      if (discCollidesExact(g, prev.x + a * (s.x - prev.x), prev.y + a * (s.y - prev.y), r)) return true;
    }
    prev = s;
  }
  return false;
}

bool canStopExact(const OccupancyGrid& g, const State& s, const RobotLimits& l, double dt) {
  std::vector<State> brake;
  State cur = s;
  for (int k = 0; k < 10000 && (cur.v != 0.0 || cur.omega != 0.0); ++k) {
    const double dv = std::clamp(-cur.v, -l.maxAccel * dt, l.maxAccel * dt);
    const double dw = std::clamp(-cur.omega, -l.maxAlpha * dt, l.maxAlpha * dt);
    State next = cur;
    rk4(next, dv / dt, dw / dt, dt, 4);
    next.v = cur.v + dv;
    next.omega = cur.omega + dw;
    brake.push_back(next);
    cur = next;
  }
  return !sweptCollidesExact(g, s, brake, l.radius);
}

std::string checkTree(const TreeView& v, const OccupancyGrid& grid, const RobotLimits& l, double dt,
                      const TreeCheckOptions& o) {
  std::ostringstream err;
  if (v.root < 0 || v.root >= static_cast<int>(v.states.size())) return "no root";
  for (std::size_t k = 0; k < v.states.size(); ++k) {
    const auto& n = v.states[k];
    if (static_cast<int>(k) == v.root) {
      if (n.parent != -1) err << "root has a parent; ";
      continue;
    }
    if (n.parent < 0 || n.parent >= static_cast<int>(v.states.size())) {
      err << "state " << k << " has no valid parent; ";
      continue;
    }
    if (n.edge.empty()) {
      err << "state " << k << " has an empty edge; ";
      continue;
    }
    const auto& p = v.states[n.parent];
    State prev = p.x;
    for (std::size_t e = 0; e < n.edge.size(); ++e) {
      const std::string s = checkStep(prev, n.edge[e], l, dt);
      if (!s.empty()) {
        err << "state " << k << " edge step " << e << ": " << s;
        break;
      }
      prev = n.edge[e];
    }
    const State& last = n.edge.back();
    if (last.x != n.x.x || last.y != n.x.y || last.v != n.x.v || last.omega != n.x.omega) {
      err << "state " << k << " does not end at its edge's last state; ";
    }
    if (std::abs(p.cost + dt * static_cast<double>(n.edge.size()) - n.cost) > 1e-6) {
      err << "state " << k << " cost is not parent cost + edge time; ";
    }
    if (o.collisions && sweptCollidesExact(grid, p.x, n.edge, l.radius))
      err << "state " << k << " edge collides; ";
    if (o.collisions && !canStopExact(grid, n.x, l, dt)) err << "state " << k << " cannot stop safely; ";
  }
  // State tree acyclic and rooted.
  for (std::size_t k = 0; k < v.states.size(); ++k) {
    int x = static_cast<int>(k);
    std::size_t steps = 0;
    while (x != v.root && x >= 0 && steps++ <= v.states.size()) x = v.states[x].parent;
    if (x != v.root) err << "state " << k << " does not reach the root; ";
  }
  if (!v.workspace.empty()) {
    const int wroot = v.states[v.root].workspaceNode;
    for (std::size_t k = 0; k < v.workspace.size(); ++k) {
      const auto& w = v.workspace[k];
      if (w.stateNode < 0 || w.stateNode >= static_cast<int>(v.states.size()) ||
          v.states[w.stateNode].workspaceNode != static_cast<int>(k)) {
        err << "workspace " << k << " and its state node do not point at each other; ";
        continue;
      }
      const State& s = v.states[w.stateNode].x;
      if (o.extendRadius >= 0.0 && std::hypot(s.x - w.q.x, s.y - w.q.y) > o.extendRadius + 1e-9) {
        err << "workspace " << k << " is farther than E_r from its state; ";
      }
      int n = static_cast<int>(k);
      std::size_t steps = 0;
      while (n >= 0 && n != wroot && steps++ <= v.workspace.size()) n = v.workspace[n].parent;
      if (n != wroot) err << "workspace " << k << " does not reach the workspace root; ";
    }
    if (v.workspace[wroot].parent != -1) err << "workspace root has a parent; ";
  }
  return err.str();
}

std::string checkTrajectory(const Trajectory& t, const OccupancyGrid& grid, const RobotLimits& l, double dt) {
  std::ostringstream err;
  if (t.points.empty()) return "empty trajectory";
  std::vector<State> states;
  for (std::size_t k = 1; k < t.points.size(); ++k) {
    const auto& a = t.points[k - 1];
    const auto& b = t.points[k];
    if (std::abs(b.t - a.t - dt) > 1e-6) err << "point " << k << " is not one cycle after the previous; ";
    const std::string s = checkStep(toState(a), toState(b), l, dt);
    if (!s.empty()) {
      err << "point " << k << ": " << s;
      break;
    }
    states.push_back(toState(b));
  }
  if (sweptCollidesExact(grid, toState(t.points.front()), states, l.radius)) err << "trajectory collides; ";
  return err.str();
}

}  // namespace dtrrt::test
