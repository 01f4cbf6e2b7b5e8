# The showcase kitchen of the paper (Rungger/Stursberg, ICINCO 2008, Sect. 4):
# a service robot lays the table, driving between the kitchenette, the table,
# the refrigerator and a counter while two persons cross the room.
#
# Frame: metres, origin at the lower-left (south-west) corner, x east, y north.
# Headings: phi is the paper's heading, measured from +y towards +x
# (phi = 0 faces north, phi = pi/2 east); `yaw` (REP-103) may be used instead.
# The room is 8 m x 6 m; every passage is at least 1.6 m wide (the 1.1 m gap
# between kitchenette and fridge is a dead-end niche, not a passage).
name: kitchen
duration_s: 60
seed: 1

map:
  size: [8.0, 6.0]
  resolution: 0.05
  border_walls: 0.1
  shapes:
    - {name: kitchenette, type: rectangle, center: [2.0, 5.6], size: [3.0, 0.6]}
    - {name: fridge, type: rectangle, center: [5.0, 5.55], size: [0.8, 0.7]}
    - {name: counter, type: rectangle, center: [7.6, 3.4], size: [0.6, 2.4]}
    - {name: table, type: rectangle, center: [3.5, 2.8], size: [1.8, 1.0]}
    - {name: chair_left, type: circle, center: [3.0, 1.95], radius: 0.22}
    - {name: chair_right, type: circle, center: [4.0, 1.95], radius: 0.22}
    - {name: corner_shelf, type: polygon, points: [[0.1, 0.1], [1.0, 0.1], [0.1, 1.0]]}

places:
  kitchenette: {x: 2.0, y: 4.75, phi: 0.0}        # facing the kitchenette (north)
  table: {x: 4.95, y: 2.8, phi: -1.5707963267948966}  # east of the table, facing west
  fridge: {x: 5.0, y: 4.65, phi: 0.0}             # facing the fridge door (north)
  counter: {x: 6.75, y: 3.4, phi: 1.5707963267948966}  # facing the counter (east)
  dock: {x: 1.6, y: 1.3, phi: 0.0}

robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 1.2
  start: {x: 1.6, y: 1.3, phi: 0.0}

persons:
  # Walks the length of the room between the table and the kitchenette.
  - name: anna
    radius: 0.25
    route: [[0.8, 4.3], [6.6, 4.1]]
    loop: true
    speed: [0.5, 1.1]
    dwell: [0.5, 3.0]
  # Zig-zags from the kitchenette past the table's north side to the fridge
  # and back along the kitchenette, crossing anna's corridor twice.
  - name: ben
    radius: 0.25
    route: [[1.0, 4.85], [3.5, 3.75], [5.9, 4.85]]
    loop: true
    speed: [0.4, 0.9]
    dwell: [1.0, 4.0]

sensing:
  measurement_noise: 0.02

tasks:
  - {object: plate, from: kitchenette, to: table}
  - {object: cup, from: kitchenette, to: table}
  - {object: milk, from: fridge, to: table}
  - {object: bread, from: counter, to: table}
  - {object: cutlery, from: kitchenette, to: table}
  - {object: butter, from: fridge, to: table}

planning:
  # 231 drivable 0.35 m cells x 4 headings = 924 states; one forward
  # primitive drives one cell in T = 2 s (the defaults of planning_config.h).
  cell_size_m: 0.35
  heading_bins: 4
  primitive_time_s: 2.0
  speed_factor_m_s: 0.175
  learner: sarsa

control:
  dt_s: 0.1
  horizon: 10

knowledge_base:
  enabled: true
