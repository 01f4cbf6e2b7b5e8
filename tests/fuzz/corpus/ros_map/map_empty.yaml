# expect: tests/data/bad/map_empty.yaml: a map file must be a YAML mapping with keys image, resolution, origin, negate, occupied_thresh, free_thresh, found nothing

--8<-- image
