# The robot of the DT-RRT paper (Section V-A): a circular two-wheeled differential-drive robot.
name: paper_sim
radius: 0.25                   # m
max_linear_velocity: 1.0       # m/s, no backward motion
max_angular_velocity: 30.0     # deg/s
max_linear_acceleration: 0.6   # m/s^2
max_angular_acceleration: 30.0 # deg/s^2
