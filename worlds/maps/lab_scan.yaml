# lab_scan: a small ROS map_server map (2.5 m x 2.0 m at 0.05 m) made for antnav:
# walls two pixels thick, a box and a round obstacle, unknown outside the walls.
image: lab_scan.pgm
resolution: 0.05
origin: [-0.5, -0.25, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
