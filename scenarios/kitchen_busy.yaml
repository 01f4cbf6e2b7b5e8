# The showcase kitchen (kitchen.yaml) with a third person: carla walks the
# south side of the room from the dock's corner to the counter's and back,
# across the robot's ways from the dock and to the counter.
name: kitchen_busy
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
  # z2 (half speed and turn rate) within this distance of a person. The
  # paper gives no value; 0.8 m is a tuned one from an earlier round (the
  # commit log has its figures), inside Hall's personal distance of
  # 0.45-1.2 m, kept because the suite's baselines were measured with it.
  slow_radius: 0.8
  start: {x: 1.6, y: 1.3, phi: 0.0}

persons:
  # Both persons cross the room between the kitchenette and the table, across
  # the robot's ways from the dock to the kitchenette and from the kitchenette
  # to the table, but keep at least 1.0 m from every place's pose: people do
  # not walk through the spot where the robot works at a counter (they did,
  # and walked into the robot while it picked or placed).
  # Walks the length of the room north of the table and back.
  - name: anna
    radius: 0.25
    route: [[0.6, 3.7], [4.0, 3.7]]
    loop: true
    speed: [0.5, 1.1]
    dwell: [0.5, 3.0]
  # Comes out of the niche between the kitchenette and the fridge, crosses
  # anna's corridor to the west wall and walks back the same way.
  - name: ben
    radius: 0.25
    route: [[4.0, 5.4], [3.6, 3.75], [0.7, 3.45], [3.6, 3.75]]
    loop: true
    speed: [0.4, 0.9]
    dwell: [1.0, 4.0]
  # Walks east along the south wall, turns north towards the counter's
  # corner (1.5 m short of the counter's and the table's work spots) and
  # comes back.
  - name: carla
    radius: 0.25
    route: [[2.4, 0.8], [6.2, 0.8], [6.2, 2.0]]
    loop: true
    speed: [0.5, 1.2]
    dwell: [0.5, 3.0]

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
  # Learning episodes may run longer than the 300-step return horizon, so that
  # an episode from a zero Q-table still reaches the table (the paper's first
  # runs return about -800).
  episode_max_steps: 5000

control:
  dt_s: 0.1
  horizon: 10

knowledge_base:
  enabled: true

# No adaptation: block: the mode switch diagram is the built-in kitchen's
# (scenarios/kitchen.yaml), its one source.
