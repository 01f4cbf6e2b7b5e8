# expect: tests/data/bad/map_neg_res.yaml:3:13: resolution: must be positive (metres per cell), found '-0.05'
image: ../maps/room.pgm
resolution: -0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
