# expect: tests/data/bad/map_png_truncated.png: image: unreadable PNG image: the file ends before the image data does (libpng: Read Error)
image: map_png_truncated.png
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
