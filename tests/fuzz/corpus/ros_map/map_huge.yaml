# expect: tests/data/bad/map_huge.pgm:2:1: image: 100000 x 100000 pixels is above the cap of 20000 per side
image: map.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196

--8<-- image
P5
100000 100000
255
