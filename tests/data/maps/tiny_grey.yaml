# A 2 x 2 grey PNG map, its top row free (254) and its bottom row black: map_server reads PNG.
image: tiny_grey.png
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
