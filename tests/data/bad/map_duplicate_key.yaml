# expect: tests/data/bad/map_duplicate_key.yaml:8:1: resolution: duplicate key (first on line 3)
image: ../maps/room.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
resolution: 0.1
