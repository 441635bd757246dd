# The demo node set. Mixed vendors: the planner (offboard side) on Fast DDS, the robot and its onboard nodes on Cyclone DDS.
# Run: build/bin/dtrrt_launch deploy/demo-mixed.yaml   (or: bash scripts/demo.sh)
# Override with --domain N, --namespace NS, or --set out_dir=DIR / goal_x=... / goal_y=...
domain: 7
namespace: demo
dds: fastdds
vars:
  out_dir: "${yaml_dir}/../build/demo"
  goal_x: "14.5"
  goal_y: "8.5"
  start_x: "1.5"
  start_y: "2.0"
  bridge_port: "8765"
nodes:
  - name: sim
    exec: sim_node
    dds: cyclonedds
    args: [--world, "${yaml_dir}/worlds/demo.world.yaml", --robot, "${yaml_dir}/config/robot.yaml",
           --start-x, "${start_x}", --start-y, "${start_y}", --summary-file, "${out_dir}/sim_summary.json"]
    ready: "sim ready"
    ready_timeout_s: 20
  - name: controller
    exec: controller_node
    dds: cyclonedds
    args: [--robot, "${yaml_dir}/config/robot.yaml", --summary-file, "${out_dir}/controller_summary.json"]
    ready: "controller ready"
    ready_timeout_s: 20
  - name: mapping
    exec: mapping
    dds: cyclonedds
    args: [--map, "${yaml_dir}/maps/demo.map.yaml"]
    ready: "ready: "
    ready_timeout_s: 20
  - name: localization
    exec: localization
    dds: cyclonedds
    args: [--noise-sigma-xy, "0.01", --noise-sigma-theta, "0.005", --noise-latency-s, "0.02", --noise-rate-hz, "20"]
    ready: "ready: "
    ready_timeout_s: 20
  - name: planner
    exec: planner_node
    dds: fastdds
    args: [--robot, "${yaml_dir}/config/robot.yaml"]
    ready: "planner ready"
    ready_timeout_s: 20
  - name: bridge
    exec: bridge
    dds: fastdds
    args: [--port, "${bridge_port}"]
    ready: "bridge ready"
    ready_timeout_s: 20
    required: false  # a busy port costs the viewer, not the demo
  - name: mission
    exec: mission
    dds: fastdds
    after: [sim, controller, mapping, localization, planner]
    args: [--goal-x, "${goal_x}", --goal-y, "${goal_y}", --robot, "${yaml_dir}/config/robot.yaml",
           --svg, "${out_dir}/demo.svg", --summary, "${out_dir}/summary.json", --timeout-s, "150"]
    exit_with: true
