# deploy/ros2-robot.yaml split over two computers, this half on the robot's: the onboard controller, the part
# that must keep braking when the link drops. The offboard half (ros2-robot-offboard.yaml: mapping, planner,
# bridge) runs on another computer. The containers use the host's network stack, so DDS talks on the interface
# you name and to the peers you name, and nothing else: README "Drive your robot".
#
#   DTRRT_DDS_INTERFACE=eth0 DTRRT_DDS_PEER=10.0.0.1 DTRRT_ROBOT=/config/my_robot.yaml \
#     podman-compose -f deploy/compose/ros2-robot-onboard.yaml up
#
# The robot file is read inside the container: mount it (DTRRT_CONFIG_DIR, default deploy/config) at /config.
x-node: &node
  image: ${DTRRT_IMAGE:-dtrrt:latest}
  pull_policy: never
  network_mode: host
  restart: on-failure
  volumes: ["${DTRRT_CONFIG_DIR:-../config}:/config:ro"]
  environment:
    DTRRT_DDS: ${DTRRT_DDS:-fastdds}
    DTRRT_DOMAIN: ${DTRRT_DOMAIN:-0}
    DTRRT_DDS_INTERFACE: ${DTRRT_DDS_INTERFACE:?name the interface that joins the robot and the offboard computer}
    DTRRT_DDS_PEER: ${DTRRT_DDS_PEER:?name the offboard computer's address}

services:
  controller:
    <<: *node
    command: [controller_node, --robot, "${DTRRT_ROBOT:-/config/robot.yaml}",
              --cmd-vel-topic, "${DTRRT_CMD_VEL_TOPIC:-cmd_vel}", --cmd-vel-stamped, "${DTRRT_CMD_VEL_STAMPED:-false}",
              --base-frame, "${DTRRT_BASE_FRAME:-base_link}", --odom-topic, "${DTRRT_ODOM_TOPIC:-odom}",
              --scan-topic, "${DTRRT_SCAN_TOPIC:-scan}"]
