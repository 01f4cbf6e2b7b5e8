# expect: tests/data/bad/map_negate_two.yaml:5:9: negate: must be 0 or 1, found '2'
image: ../maps/room.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 2
occupied_thresh: 0.65
free_thresh: 0.196
