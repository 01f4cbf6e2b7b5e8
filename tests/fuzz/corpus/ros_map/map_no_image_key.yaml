# expect: tests/data/bad/map_no_image_key.yaml:2:1: image: missing required key
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196

--8<-- image
