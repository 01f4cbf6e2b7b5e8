# A warehouse-sized map for the planning benchmarks (issue 12): 30 m x 50 m
# at 0.03 m (1000 x 1667 cells), five double rows of racks with 2.6 m aisles
# and a 4 m cross aisle. No persons: `strata plan ... --persons none`.
name: warehouse_30x50
duration_s: 600
seed: 1

map:
  size: [30.0, 50.0]
  resolution: 0.03
  border_walls: 0.1
  shapes:
    - {name: rack_1s, type: rectangle, center: [4.0, 13.0], size: [1.6, 17.0]}
    - {name: rack_1n, type: rectangle, center: [4.0, 37.0], size: [1.6, 17.0]}
    - {name: rack_2s, type: rectangle, center: [8.2, 13.0], size: [1.6, 17.0]}
    - {name: rack_2n, type: rectangle, center: [8.2, 37.0], size: [1.6, 17.0]}
    - {name: rack_3s, type: rectangle, center: [12.4, 13.0], size: [1.6, 17.0]}
    - {name: rack_3n, type: rectangle, center: [12.4, 37.0], size: [1.6, 17.0]}
    - {name: rack_4s, type: rectangle, center: [16.6, 13.0], size: [1.6, 17.0]}
    - {name: rack_4n, type: rectangle, center: [16.6, 37.0], size: [1.6, 17.0]}
    - {name: rack_5s, type: rectangle, center: [20.8, 13.0], size: [1.6, 17.0]}
    - {name: rack_5n, type: rectangle, center: [20.8, 37.0], size: [1.6, 17.0]}
    - {name: office, type: rectangle, center: [27.0, 46.5], size: [5.0, 6.0]}

places:
  dock: {x: 1.5, y: 1.5, phi: 0.0}
  aisle_2: {x: 6.1, y: 30.0, phi: 0.0}
  aisle_4: {x: 14.5, y: 20.0, phi: 3.141592653589793}
  shipping: {x: 27.0, y: 3.0, phi: 1.5707963267948966}
  far_corner: {x: 22.5, y: 47.0, phi: 0.0}

robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 0.8
  start: {x: 1.5, y: 1.5, phi: 0.0}

persons: []

tasks:
  - {object: pallet, from: dock, to: far_corner}
