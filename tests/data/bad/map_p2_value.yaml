# expect: tests/data/bad/map_p2_value.pgm:6:5: image: pixel value 300 exceeds maxval 255
image: map_p2_value.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
