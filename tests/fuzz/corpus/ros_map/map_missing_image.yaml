# expect: tests/data/bad/map_missing_image.yaml:2:8: image: cannot open 'tests/data/bad/map_nothere.pgm': No such file or directory
image: map.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196

--8<-- image
