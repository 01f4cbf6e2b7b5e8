# expect: tests/data/bad/map_nan_res.yaml:3:13: resolution: must be a finite number, found '.nan'
image: ../maps/room.pgm
resolution: .nan
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
