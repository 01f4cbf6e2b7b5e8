# expect: tests/data/bad/map_bad_mode.yaml:8:7: mode: must be trinary, scale or raw, found 'binary'
image: ../maps/room.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: binary
