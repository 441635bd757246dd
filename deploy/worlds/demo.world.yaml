# The demo's world: the planner's map plus obstacles the planner does not know about. The robot's laser sees
# them, mapping folds them into the map, and the planner replans around them.
map: ../maps/demo.map.yaml
obstacles:
  - name: crate across the short cut
    box: [1.0, 1.0]
    at: [7.0, 4.6]
  - name: bin by the shelf
    circle: 0.35
    at: [11.0, 4.6]
