# Offboard/onboard: the planner, mapping and mission run on the offboard computer; the robot's controller_node
# (trajectory in, cmd_vel out), its base (sim_node) and localization on the robot. Run it with deploy/run.sh split (deploy/README.md).
# Each container stands for a computer's network stack, and the only network any of them has is `link`
# (internal: no route out), so everything between the groups crosses it. DDS is bound to the container's eth0
# (and loopback); discovery works with or without multicast on the link, through unicast peers named by service.
# The scenario defaults to the demo's world; DTRRT_WORLD, DTRRT_MAP, DTRRT_START_*, DTRRT_GOAL_* change it.
x-node: &node
  image: ${DTRRT_IMAGE:-dtrrt:latest}
  pull_policy: never
  networks: [link]
  restart: on-failure
  volumes: ["${DTRRT_OUT_DIR:-../../build/compose}:/out"]
  environment: &env
    DTRRT_DDS: ${DTRRT_DDS:-fastdds}
    DTRRT_DOMAIN: ${DTRRT_DOMAIN:-8}
    DTRRT_NAMESPACE: ${DTRRT_NAMESPACE:-split}
    DTRRT_DDS_INTERFACE: eth0
    DTRRT_CYCLONEDDS_XML:  # no value: the caller's, when set (expert override, libs/transport/README.md)
    # The long-running nodes; mission is found when it announces itself to them.
    DTRRT_DDS_PEER: sim,controller,localization,mapping,planner

services:
  # The offboard computer.
  planner:
    <<: *node
    labels: {dtrrt.group: offboard}
    command: [planner_node, --robot, "${DTRRT_ROBOT:-/dtrrt/deploy/config/robot.yaml}"]
  mapping:
    <<: *node
    labels: {dtrrt.group: offboard}
    command: [mapping, --map, "${DTRRT_MAP:-/dtrrt/deploy/maps/demo.map.yaml}"]
  mission:
    <<: *node
    labels: {dtrrt.group: offboard}
    restart: "no"
    depends_on: [sim, controller, localization, mapping, planner]
    command: [mission, --goal-x, "${DTRRT_GOAL_X:-14.5}", --goal-y, "${DTRRT_GOAL_Y:-8.5}",
              --robot, "${DTRRT_ROBOT:-/dtrrt/deploy/config/robot.yaml}", --timeout-s, "${DTRRT_TIMEOUT_S:-150}",
              --svg, /out/split.svg, --summary, /out/summary.json]
  # The robot. Its nodes run Cyclone DDS: Debian's Fast DDS 2.9.1 lacks the 2024-25 fixes of remote crashes by
  # one malformed packet, before any authentication (CVE-2025-64438 and others, SECURITY.md), and the robot is
  # the side that must keep braking on its own. DTRRT_ONBOARD_DDS picks another vendor for it.
  sim:
    <<: *node
    labels: {dtrrt.group: onboard}
    environment:
      <<: *env
      DTRRT_DDS: ${DTRRT_ONBOARD_DDS:-cyclonedds}
    command: [sim_node, --world, "${DTRRT_WORLD:-/dtrrt/deploy/worlds/demo.world.yaml}",
              --robot, "${DTRRT_ROBOT:-/dtrrt/deploy/config/robot.yaml}", --start-x, "${DTRRT_START_X:-1.5}",
              --start-y, "${DTRRT_START_Y:-2.0}", --start-theta, "${DTRRT_START_THETA:-0}",
              --summary-file, /out/sim_summary.json]
  controller:
    <<: *node
    labels: {dtrrt.group: onboard}
    environment:
      <<: *env
      DTRRT_DDS: ${DTRRT_ONBOARD_DDS:-cyclonedds}  # onboard: see sim
    command: [controller_node, --robot, "${DTRRT_ROBOT:-/dtrrt/deploy/config/robot.yaml}", --summary-file,
              /out/controller_summary.json]
  localization:
    <<: *node
    labels: {dtrrt.group: onboard}
    environment:
      <<: *env
      DTRRT_DDS: ${DTRRT_ONBOARD_DDS:-cyclonedds}  # onboard: see sim
    command: [localization, --noise-sigma-xy, "0.01", --noise-sigma-theta, "0.005", --noise-latency-s, "0.02",
              --noise-rate-hz, "20"]

networks:
  link:
    internal: true
