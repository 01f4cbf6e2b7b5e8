# expect: tests/data/bad/map_origin_short.yaml:4:9: origin: must be a list of 3 numbers [x, y, yaw], found 2 elements
image: ../maps/room.pgm
resolution: 0.05
origin: [-1.0, -0.5]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
