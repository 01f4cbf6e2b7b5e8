# expect: tests/data/bad/map_typo_key.yaml:2:1: occupied_thresh: missing required key (line 7 has 'occupied_threshold': a typo?)
image: ../maps/room.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
free_thresh: 0.196
occupied_threshold: 0.65
