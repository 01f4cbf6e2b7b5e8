# A delivery mission in a real warehouse map: Navigation2's depot
# (maps/depot.yaml, Apache-2.0, see maps/NOTICE), 30.2 m x 15.35 m at
# 0.05 m. The robot brings parts from the inbound area to two racks' aisle
# ends and returns an empty tote, while a picker walks the main aisle and a
# second person crosses it between the racks and the open floor.
#
# Frame: the map's (origin at the lower-left pixel), metres.
name: depot
duration_s: 60
seed: 1

map:
  map_yaml: maps/depot.yaml

places:
  inbound: {x: 3.0, y: 12.0, yaw: 3.141592653589793}
  rack_aisle: {x: 16.0, y: 8.0, yaw: -1.5707963267948966}
  outbound: {x: 26.0, y: 9.0, yaw: 0.0}
  dock: {x: 3.0, y: 8.0, yaw: 3.141592653589793}

robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 0.8
  start: {x: 3.0, y: 8.0, yaw: 0.0}

persons:
  # Walks the open floor's length and back.
  - name: picker
    radius: 0.25
    route: [[6.0, 10.0], [24.0, 10.0]]
    loop: true
    speed: [0.5, 1.2]
    dwell: [1.0, 5.0]
  # Crosses from the upper floor down to the racks and back.
  - name: clerk
    radius: 0.25
    route: [[20.0, 13.5], [20.0, 7.0]]
    loop: true
    speed: [0.5, 1.1]
    dwell: [1.0, 4.0]

sensing:
  measurement_noise: 0.02

tasks:
  - {object: parts_1, from: inbound, to: rack_aisle}
  - {object: parts_2, from: inbound, to: outbound}
  - {object: tote, from: outbound, to: inbound}

planning:
  # 0.5 m cells on the 30 m x 15 m floor: about 1700 cells x 4 headings.
  cell_size_m: 0.5
  heading_bins: 4
  primitive_time_s: 2.0
  speed_factor_m_s: 0.25
  learner: sarsa
  episode_max_steps: 5000

control:
  dt_s: 0.1
  horizon: 10

knowledge_base:
  enabled: true
