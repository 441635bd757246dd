#pragma once
// The simulated world: a static occupancy map (which may hold more than the planner's map) plus shapes from
// the config, each static or moving back and forth along a path. It answers the two questions the simulator
// asks: how far is the nearest obstacle (collision, clearance), and where does a laser ray hit.
#include <memory>
#include <string>
#include <vector>

#include "dtrrt/core/distance_field.hpp"
#include "dtrrt/core/types.hpp"

namespace dtrrt::sim {

struct Shape {
  enum class Kind { Circle, Box };
  Kind kind = Kind::Circle;
  double radius = 0.5;              ///< circle
  double halfX = 0.5, halfY = 0.5;  ///< box, axis-aligned, around its centre
  std::vector<core::Point2> path;   ///< centre waypoints; one point = static
  double speed = 0.0;               ///< m/s along the path, back and forth
  std::string name;

  core::Point2 centreAt(double t) const;
  /// Signed distance from p to the shape's boundary at time t (negative inside).
  double distance(core::Point2 p, double t) const;
  /// Distance along the unit ray (o, d) to the first hit at time t, or infinity.
  double rayHit(core::Point2 o, core::Point2 d, double t) const;
};

class World {
 public:
  World(std::shared_ptr<const core::DistanceField> field, std::vector<Shape> shapes)
      : field_(std::move(field)), shapes_(std::move(shapes)) {}

  /// Distance from p to the nearest obstacle at time t (0 outside the map, which counts as a wall). Near
  /// obstacles it is exact (to the squares of the occupied cells), unlike the planner's conservative field,
  /// so that a collision reported here is a real contact.
  double clearance(core::Point2 p, double t) const;
  /// Range of the first obstacle along the ray from o with heading `angle`, capped at maxRange.
  double rayCast(core::Point2 o, double angle, double maxRange, double t) const;

  const core::DistanceField& field() const { return *field_; }
  const std::vector<Shape>& shapes() const { return shapes_; }
  void addShape(Shape shape) { shapes_.push_back(std::move(shape)); }
  /// The other robots of a shared world (a fleet): discs where their simulators last said they were. They
  /// block the laser and count as contacts like any obstacle.
  void setOtherRobots(std::vector<Shape> others) { others_ = std::move(others); }
  const std::vector<Shape>& otherRobots() const { return others_; }

 private:
  double gridRay(core::Point2 o, core::Point2 d, double maxRange) const;
  double gridClearance(core::Point2 p) const;

  std::shared_ptr<const core::DistanceField> field_;
  std::vector<Shape> shapes_;
  std::vector<Shape> others_;
};

}  // namespace dtrrt::sim
