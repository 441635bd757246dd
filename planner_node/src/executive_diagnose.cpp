// Why nothing grows from a start: the clearance there, the nearest obstacle, and what edges toward every
// direction ran into. Said in the planner's status when the robot cannot set off.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <limits>

#include "executive.hpp"

namespace dtrrt::planner {
namespace {

/// Centre of the obstacle cell nearest to (x, y) within `reach` m, if any.
std::optional<core::Point2> nearestObstacle(const core::DistanceField& field, double x, double y,
                                            double reach) {
  const core::OccupancyGrid& g = field.grid();
  int ci = 0, cj = 0;
  g.worldToCell(x, y, ci, cj);
  const int r = static_cast<int>(std::ceil(reach / g.resolution));
  std::optional<core::Point2> best;
  double bestD = std::numeric_limits<double>::infinity();
  for (int j = cj - r; j <= cj + r; ++j) {
    for (int i = ci - r; i <= ci + r; ++i) {
      if (!g.inBounds(i, j) || !field.isObstacle(i, j)) continue;
      const core::Point2 c = g.cellCenter(i, j);
      const double d = std::hypot(c.x - x, c.y - y);
      if (d < bestD) {
        bestD = d;
        best = c;
      }
    }
  }
  return best;
}

}  // namespace

std::string Executive::whyNothingLeaves(const core::State& start) const {
  const core::CollisionChecker* checker = planner_->checker();
  const core::DistanceField& field = checker->field();
  const double clearance = field.clearance(start.x, start.y) - limits_.radius;
  std::string where =
      fmt::format("at ({:.2f}, {:.2f}) the clearance is {:.3f} m", start.x, start.y, clearance);
  if (const auto obstacle = nearestObstacle(field, start.x, start.y, limits_.radius + 1.0)) {
    where += fmt::format(", nearest obstacle at ({:.2f}, {:.2f})", obstacle->x, obstacle->y);
  } else if (clearance <= 0.0) {
    where += ", at the map's edge";
  }
  if (clearance <= 0.0) return where + ": the robot's disc overlaps it";
  // Edges as the tree would try them: toward 16 directions, one extension step away, ending stopped or
  // moving.
  std::array<int, 4> outcomes{};
  std::vector<core::State> edge;
  const double step = std::min(params_.stepLength, 1.0);
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * core::kPi * k / 16.0;
    const core::Point2 target{start.x + step * std::cos(a), start.y + step * std::sin(a)};
    for (const core::NodeType type : {core::NodeType::Stop, core::NodeType::Move}) {
      const auto o = planner_->edgeGenerator().generate(start, target, type, checker, edge);
      ++outcomes[static_cast<std::size_t>(o)];
    }
  }
  using O = core::EdgeOutcome;
  return where +
         fmt::format(
             "; of 32 edges toward 16 directions {:.1f} m away, {} reached, {} collide, {} cannot stop "
             "safely, {} miss their target",
             step, outcomes[static_cast<std::size_t>(O::Reached)],
             outcomes[static_cast<std::size_t>(O::Collision)], outcomes[static_cast<std::size_t>(O::Unsafe)],
             outcomes[static_cast<std::size_t>(O::Missed)]);
}

}  // namespace dtrrt::planner
