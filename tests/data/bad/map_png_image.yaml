# expect: tests/data/bad/map_png_image.png:1:1: image: not a PGM image: expected magic P5 (binary) or P2 (ASCII), found a PNG image
image: map_png_image.png
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
