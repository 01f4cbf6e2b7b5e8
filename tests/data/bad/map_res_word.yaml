# expect: tests/data/bad/map_res_word.yaml:3:13: resolution: must be a number, found 'fine'
image: ../maps/room.pgm
resolution: fine
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
