# The demo (deploy/demo-fastdds.yaml) in containers, one per process: run it with deploy/run.sh demo, or see
# deploy/README.md for docker compose and podman-compose by hand. mission's exit code is the result; the summary,
# the sim summary and demo.svg land in DTRRT_OUT_DIR.
# Every container talks DDS on its own eth0 (and loopback), never the host's interfaces: the one network is
# internal, and discovery also works without multicast, through unicast peers named by service.
x-node: &node
  image: ${DTRRT_IMAGE:-dtrrt:latest}
  pull_policy: never
  networks: [demo]
  restart: on-failure
  volumes: ["${DTRRT_OUT_DIR:-../../build/compose}:/out"]
  environment: &env
    DTRRT_DDS: ${DTRRT_DDS:-fastdds}
    DTRRT_DOMAIN: ${DTRRT_DOMAIN:-7}
    DTRRT_NAMESPACE: ${DTRRT_NAMESPACE:-demo}
    DTRRT_DDS_INTERFACE: eth0
    DTRRT_CYCLONEDDS_XML:  # no value: the caller's, when set (expert override, libs/transport/README.md)
    # The long-running nodes; mission is found when it announces itself to them.
    DTRRT_DDS_PEER: sim,controller,mapping,localization,planner

services:
  # The robot's nodes (sim, controller, localization) run Cyclone DDS: Debian's Fast DDS 2.9.1 lacks the 2024-25 fixes of
  # remote crashes by one malformed packet, before any authentication (CVE-2025-64438 and others,
  # SECURITY.md). DTRRT_ONBOARD_DDS picks another vendor for them.
  sim:
    <<: *node
    environment:
      <<: *env
      DTRRT_DDS: ${DTRRT_ONBOARD_DDS:-cyclonedds}
    command: [sim_node, --world, /dtrrt/deploy/worlds/demo.world.yaml, --robot, /dtrrt/deploy/config/robot.yaml,
              --start-x, "1.5", --start-y, "2.0", --summary-file, /out/sim_summary.json]
  controller:
    <<: *node
    environment:
      <<: *env
      DTRRT_DDS: ${DTRRT_ONBOARD_DDS:-cyclonedds}  # onboard: see sim
    command: [controller_node, --robot, /dtrrt/deploy/config/robot.yaml, --summary-file,
              /out/controller_summary.json]
  mapping:
    <<: *node
    command: [mapping, --map, /dtrrt/deploy/maps/demo.map.yaml]
  localization:
    <<: *node
    environment:
      <<: *env
      DTRRT_DDS: ${DTRRT_ONBOARD_DDS:-cyclonedds}  # onboard: see sim
    command: [localization, --noise-sigma-xy, "0.01", --noise-sigma-theta, "0.005", --noise-latency-s, "0.02",
              --noise-rate-hz, "20"]
  planner:
    <<: *node
    command: [planner_node, --robot, /dtrrt/deploy/config/robot.yaml]
  mission:
    <<: *node
    restart: "no"
    depends_on: [sim, controller, mapping, localization, planner]
    command: [mission, --goal-x, "14.5", --goal-y, "8.5", --robot, /dtrrt/deploy/config/robot.yaml,
              --svg, /out/demo.svg, --summary, /out/summary.json, --timeout-s, "150"]

networks:
  demo:
    internal: true
