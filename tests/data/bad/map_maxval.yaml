# expect: tests/data/bad/map_maxval.pgm:3:1: image: maxval must be 1..65535, found 0
image: map_maxval.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
