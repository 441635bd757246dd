# A fleet in one world: N robots in the hall, each in its own namespace (robot1, robot2, ...) with its own
# simulator, mapping, localization, planner and mission, all on one domain. The simulators share the world on
# /fleet/bodies, so each robot's laser sees the others; its mapping folds them into its map as they come and
# go, and its planner avoids them like any obstacle.
# Run: build/bin/dtrrt_launch deploy/fleet.yaml --robots 4      (1 to 8; the routes below cross in the middle)
# Each robot's summaries go to ${out_dir}/robotK/.
domain: 8
namespace: ""
dds: fastdds
vars:
  out_dir: "${yaml_dir}/../build/fleet"
  robot_file: "${yaml_dir}/config/robot.yaml"
  plan_fraction: "0.15"  # growth budget per 100 ms cycle: 15 ms a robot, so that eight fit on two cores
  timeout_s: "150"
robots:
  count: 4
  namespace: "robot${robot_index}"
  slots:  # start pose and goal per robot, in the order robots are added
    - {start_x: "2.0", start_y: "2.0", start_theta: "0.0", goal_x: "18.0", goal_y: "10.0"}
    - {start_x: "2.0", start_y: "10.0", start_theta: "0.0", goal_x: "18.0", goal_y: "2.0"}
    - {start_x: "18.0", start_y: "6.0", start_theta: "3.1416", goal_x: "2.0", goal_y: "6.0"}
    - {start_x: "10.0", start_y: "1.2", start_theta: "1.5708", goal_x: "10.0", goal_y: "10.8"}
    - {start_x: "2.0", start_y: "4.5", start_theta: "0.0", goal_x: "18.0", goal_y: "8.0"}
    - {start_x: "18.0", start_y: "4.0", start_theta: "3.1416", goal_x: "2.0", goal_y: "8.5"}
    - {start_x: "6.0", start_y: "1.2", start_theta: "1.5708", goal_x: "14.0", goal_y: "10.8"}
    - {start_x: "14.0", start_y: "1.2", start_theta: "1.5708", goal_x: "6.0", goal_y: "10.8"}
nodes:
  - name: sim
    exec: sim_node
    per_robot: true
    args: [--world, "${yaml_dir}/worlds/hall.world.yaml", --robot, "${robot_file}",
           --start-x, "${start_x}", --start-y, "${start_y}", --start-theta, "${start_theta}",
           --fleet-topic, /fleet/bodies, --summary-file, "${out_dir}/${robot}/sim_summary.json"]
    ready: "sim ready"
    ready_timeout_s: 30
  - name: controller
    exec: controller_node
    per_robot: true
    args: [--robot, "${robot_file}", --fleet-topic, /fleet/bodies,
           --summary-file, "${out_dir}/${robot}/controller_summary.json"]
    ready: "controller ready"
    ready_timeout_s: 30
  - name: mapping
    exec: mapping
    per_robot: true
    args: [--map, "${yaml_dir}/maps/hall.map.yaml"]
    ready: "ready: "
    ready_timeout_s: 30
  - name: localization
    exec: localization
    per_robot: true
    args: [--noise-sigma-xy, "0.005", --noise-sigma-theta, "0.002", --noise-rate-hz, "20"]
    ready: "ready: "
    ready_timeout_s: 30
  - name: planner
    exec: planner_node
    per_robot: true
    args: [--robot, "${robot_file}", --plan-fraction, "${plan_fraction}", --seed, "${robot_index}"]
    ready: "planner ready"
    ready_timeout_s: 30
  - name: mission
    exec: mission
    per_robot: true
    after: [sim, controller, mapping, localization, planner]
    args: [--goal-x, "${goal_x}", --goal-y, "${goal_y}", --robot, "${robot_file}",
           --summary, "${out_dir}/${robot}/summary.json", --timeout-s, "${timeout_s}"]
    exit_with: true
