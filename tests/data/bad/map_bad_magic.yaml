# expect: tests/data/bad/map_bad_magic.pgm:1:1: image: not a PGM or PNG image: expected magic P5 (binary) or P2 (ASCII), or the PNG signature, found 'P6'
image: map_bad_magic.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
