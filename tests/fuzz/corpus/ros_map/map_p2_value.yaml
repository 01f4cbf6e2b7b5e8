# expect: tests/data/bad/map_p2_value.pgm:6:5: image: pixel value 300 exceeds maxval 255
image: map.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196

--8<-- image
P2
# ASCII map with a value above maxval
4 3
255
254 254 254 254
254 300 254 254
0 0 0 0
