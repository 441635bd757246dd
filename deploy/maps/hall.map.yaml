# The fleet's hall, in the ROS map_server format: 20 x 12 m, two pillars.
image: hall.pgm
resolution: 0.05
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
