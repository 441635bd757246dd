# mapping: every key with its default (flags override these; see `mapping --help`).
map: ""                      # map_server YAML; required (or --map)
frame_id: map
pose_source: odom            # odom (nav_msgs/Odometry) or pose (PoseWithCovarianceStamped estimate)
topics:
  odom: odom
  pose: pose
  scan: scan
  map: map
  map_updates: map_updates
update_period_s: 0.2         # map updates are batched and sent at most this often
update_history: 64           # transient-local depth of map_updates
max_pose_age_s: 0.5          # a scan needs a pose received at most this long before it
map_republish_period_s: 0.0  # > 0: republish the whole merged map this often when it changed
sensor: {x: 0.0, y: 0.0, yaw: 0.0}  # laser pose in the robot frame
layer:
  hits_to_mark: 3            # consistent scans before a cell is marked
  max_evidence: 5            # evidence cap: a gone obstacle clears after at most this many scans
  static_occupied_min: 65    # static cells >= this are obstacles forever
  max_clear_range: .inf      # free space is cleared up to this range (and range_max)
  max_beams: 16384
regions:
  tile_cells: 32
  max_regions: 8
  merge_slack_cells: 256
log_level: info
