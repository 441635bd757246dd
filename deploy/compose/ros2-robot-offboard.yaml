# deploy/ros2-robot.yaml split over two computers, this half offboard: mapping, the planner and the viewer
# bridge. The robot's computer runs ros2-robot-onboard.yaml (the controller). The containers use the host's
# network stack, so DDS talks on the interface you name and to the peers you name: README "Drive your robot".
#
#   DTRRT_DDS_INTERFACE=eth0 DTRRT_DDS_PEER=10.0.0.2 DTRRT_MAP=/maps/office.yaml \
#     podman-compose -f deploy/compose/ros2-robot-offboard.yaml up
#
# The map and robot files are read inside the containers: mount their folders (DTRRT_MAPS_DIR at /maps,
# DTRRT_CONFIG_DIR at /config).
x-node: &node
  image: ${DTRRT_IMAGE:-dtrrt:latest}
  pull_policy: never
  network_mode: host
  restart: on-failure
  volumes: ["${DTRRT_MAPS_DIR:-../maps}:/maps:ro", "${DTRRT_CONFIG_DIR:-../config}:/config:ro"]
  environment:
    DTRRT_DDS: ${DTRRT_DDS:-fastdds}
    DTRRT_DOMAIN: ${DTRRT_DOMAIN:-0}
    DTRRT_DDS_INTERFACE: ${DTRRT_DDS_INTERFACE:?name the interface that joins this computer and the robot}
    DTRRT_DDS_PEER: ${DTRRT_DDS_PEER:?name the robot's address}

services:
  mapping:
    <<: *node
    command: [mapping, --map, "${DTRRT_MAP:?a map_server YAML inside the container, e.g. /maps/office.yaml}",
              --topics-odom, "${DTRRT_ODOM_TOPIC:-odom}", --topics-scan, "${DTRRT_SCAN_TOPIC:-scan}"]
  planner:
    <<: *node
    command: [planner_node, --robot, "${DTRRT_ROBOT:-/config/robot.yaml}", --pose-topic, amcl_pose]
  bridge:
    <<: *node
    command: [bridge, --port, "${DTRRT_BRIDGE_PORT:-8765}"]
