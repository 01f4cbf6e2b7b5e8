# expect: tests/data/bad/map_not_mapping.yaml:2:1: a map file must be a YAML mapping with keys image, resolution, origin, negate, occupied_thresh, free_thresh, found a list
- image: ../maps/room.pgm
- resolution: 0.05

--8<-- image
