# expect: tests/data/bad/map_thresh_range.yaml:6:18: occupied_thresh: must be in [0, 1], found '1.5'
image: ../maps/room.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 1.5
free_thresh: 0.196
