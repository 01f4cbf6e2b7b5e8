# expect: tests/data/bad/map_syntax.yaml:4:11: invalid YAML: end of sequence flow not found
image: ../maps/room.pgm
origin: [-1.0, -0.5, 0.0
resolution: 0.05
