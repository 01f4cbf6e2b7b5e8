# expect: tests/data/bad/map_header_garbage.pgm:2:1: image: expected the width (a non-negative integer), found 'wide'
image: map.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196

--8<-- image
P5
wide 10
255
