# The demo node set with DDS Security (SECURITY.md): every node authenticates with its own certificate, may write
# only its own topics, and everything on the wire is signed and encrypted.
# Run: build/bin/dtrrt_launch deploy/demo-secure.yaml   (or: bash scripts/demo.sh deploy/demo-secure.yaml)
# The first step makes a test PKI in build/pki with scripts/make_pki.sh when there is none (--set pki_dir=DIR
# for another; a real robot's PKI is made once, elsewhere, and only its public part and the node's own key
# copied to each computer).
# All nodes on Cyclone DDS: a secure node set must use one vendor (Fast DDS 2.9.1 and Cyclone DDS 0.10.2 fail
# each other's handshake, so the launcher refuses a mix), and Debian's Fast DDS 2.9.1 lacks the 2024-25 fixes
# of remote crashes before authentication, some of them only reachable with security on (SECURITY.md).
# `--dds fastdds` runs it all on Fast DDS instead.
domain: 7
namespace: demo
dds: cyclonedds
secure: "${pki_dir}"
vars:
  out_dir: "${yaml_dir}/../build/demo"
  pki_dir: "${yaml_dir}/../build/pki"
  goal_x: "14.5"
  goal_y: "8.5"
  start_x: "1.5"
  start_y: "2.0"
  bridge_port: "8765"
nodes:
  - name: pki
    exec: bash
    args: ["${yaml_dir}/../scripts/make_pki.sh", --if-missing, "${pki_dir}"]
    transport_args: false
    required: false
    ready: "^PKI "
    ready_timeout_s: 60
  - name: sim
    exec: sim_node
    after: [pki]
    args: [--world, "${yaml_dir}/worlds/demo.world.yaml", --robot, "${yaml_dir}/config/robot.yaml",
           --start-x, "${start_x}", --start-y, "${start_y}", --summary-file, "${out_dir}/sim_summary.json"]
    ready: "sim ready"
    ready_timeout_s: 20
  - name: controller
    exec: controller_node
    after: [pki]
    args: [--robot, "${yaml_dir}/config/robot.yaml", --summary-file, "${out_dir}/controller_summary.json"]
    ready: "controller ready"
    ready_timeout_s: 20
  - name: mapping
    exec: mapping
    after: [pki]
    args: [--map, "${yaml_dir}/maps/demo.map.yaml"]
    ready: "ready: "
    ready_timeout_s: 20
  - name: localization
    exec: localization
    after: [pki]
    args: [--noise-sigma-xy, "0.01", --noise-sigma-theta, "0.005", --noise-latency-s, "0.02", --noise-rate-hz, "20"]
    ready: "ready: "
    ready_timeout_s: 20
  - name: planner
    exec: planner_node
    after: [pki]
    args: [--robot, "${yaml_dir}/config/robot.yaml"]
    ready: "planner ready"
    ready_timeout_s: 20
  - name: bridge
    exec: bridge
    after: [pki]
    args: [--port, "${bridge_port}"]
    ready: "bridge ready"
    ready_timeout_s: 20
    required: false  # a busy port costs the viewer, not the demo
  - name: mission
    exec: mission
    after: [sim, controller, mapping, localization, planner]
    args: [--goal-x, "${goal_x}", --goal-y, "${goal_y}", --robot, "${yaml_dir}/config/robot.yaml",
           --svg, "${out_dir}/demo.svg", --summary, "${out_dir}/summary.json", --timeout-s, "150"]
    exit_with: true
