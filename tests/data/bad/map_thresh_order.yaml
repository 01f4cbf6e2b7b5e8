# expect: tests/data/bad/map_thresh_order.yaml:7:14: free_thresh: must be less than occupied_thresh (0.65), found '0.7'
image: ../maps/room.pgm
resolution: 0.05
origin: [-1.0, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.7
