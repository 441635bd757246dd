# localization: every key with its default (flags override these; see `localization --help`).
topics:
  ground_truth: ground_truth   # nav_msgs/Odometry from the simulator (live mode)
  pose: pose                   # geometry_msgs/PoseWithCovarianceStamped out
noise:
  sigma_xy: 0.02               # m
  sigma_theta: 0.01            # rad
  latency_s: 0.0
  rate_hz: 20.0                # 0: every ground-truth sample
  seed: 1
frame_id: map
record: ""                     # live mode: log file to write (--record)
replay: ""                     # replay this log instead (--replay)
replay_rate: 1.0               # --rate
replay_min_subscribers: 1
replay_wait_s: 5.0
replay_settle_s: 0.3
replay_restamp: false
replay_exit_when_done: true
log_level: info
