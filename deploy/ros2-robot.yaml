# Your own ROS 2 robot: mapping, the planner, the onboard controller and the viewer bridge, no simulator and no
# localization of this stack's. The robot's base provides odom (nav_msgs/Odometry) and tf odom -> base frame,
# its driver the laser scan, a localization (Nav2's AMCL, slam_toolbox) tf map -> odom, and map_server's map is
# the file named here. Goals come from outside: rviz2's "2D Goal Pose", the bridge's viewer, or an app on
# goal_pose, with ROS 2's default QoS.
#
#   build/bin/dtrrt_launch deploy/ros2-robot.yaml --set map=/path/to/map.yaml --set robot_file=ROBOT.yaml \
#       [--set cmd_vel_topic=/diff_drive_controller/cmd_vel --set cmd_vel_stamped=true] [--domain N]
#
# README "Drive your robot" gives the settings for a ros2_control diff_drive_controller base on Jazzy and a
# TurtleBot 3 or 4 on Humble. The domain is ROS_DOMAIN_ID (0 unless your robot sets it); topics are in no
# namespace, as a robot's are (--namespace NS for a namespaced robot).
domain: 0
namespace: ""
dds: fastdds  # the default RMW's vendor; Cyclone DDS reaches the same robot (--dds cyclonedds)
vars:
  map: ""                     # a map_server YAML (required)
  robot_file: "${yaml_dir}/config/robot.yaml"  # the robot's limits: at most what its base's limiter allows
  cmd_vel_topic: cmd_vel      # /diff_drive_controller/cmd_vel for ros2_control
  cmd_vel_stamped: "false"    # true: geometry_msgs/TwistStamped (ros2_control on Jazzy, Kilted bases)
  base_frame: base_link       # base_footprint for a TurtleBot 3
  odom_topic: odom            # /diff_drive_controller/odom for ros2_control
  scan_topic: scan
  laser_x: "0.0"              # the laser's mounting on the base, for mapping (the controller reads tf_static)
  laser_y: "0.0"
  laser_yaw: "0.0"
  bridge_port: "8765"
nodes:
  - name: mapping
    exec: mapping
    args: [--map, "${map}", --topics-odom, "${odom_topic}", --topics-scan, "${scan_topic}", --sensor-x, "${laser_x}",
           --sensor-y, "${laser_y}", --sensor-yaw, "${laser_yaw}"]
    ready: "ready: "
    ready_timeout_s: 30
  - name: planner
    exec: planner_node
    # The robot is placed by tf map -> odom (AMCL republishes it on every scan) with odometry; AMCL's
    # amcl_pose stands in as the pose estimate.
    args: [--robot, "${robot_file}", --pose-topic, amcl_pose]
    ready: "planner ready"
    ready_timeout_s: 30
  - name: controller
    exec: controller_node
    args: [--robot, "${robot_file}", --cmd-vel-topic, "${cmd_vel_topic}", --cmd-vel-stamped, "${cmd_vel_stamped}",
           --base-frame, "${base_frame}", --odom-topic, "${odom_topic}", --scan-topic, "${scan_topic}"]
    ready: "controller ready"
    ready_timeout_s: 30
  - name: bridge
    exec: bridge
    args: [--port, "${bridge_port}"]
    ready: "bridge ready"
    ready_timeout_s: 30
    required: false  # a busy port costs the viewer, not the robot
