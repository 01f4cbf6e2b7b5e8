# A 2 m wide, 12 m long corridor (walls 0.1 m thick on both sides): the robot
# carries two boxes from one end to the other and one back, while two persons
# walk its length in both directions, each keeping to one side. Between two
# persons side by side there is 1.2 m from centre to centre, room for the
# robot's 0.6 m body with 0.05 m to spare on each side; a person who does not
# give way leaves the robot that much.
#
# Frame: metres, origin at the lower-left corner, x along the corridor.
name: corridor
duration_s: 60
seed: 1

map:
  size: [12.0, 2.2]
  resolution: 0.05
  border_walls: 0.1

places:
  west: {x: 1.0, y: 1.1, yaw: 3.141592653589793}   # facing the west end
  east: {x: 11.0, y: 1.1, yaw: 0.0}                # facing the east end

robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 0.8
  start: {x: 1.0, y: 1.1, yaw: 0.0}

persons:
  # Walks east along the south side, turns at the far end and walks back
  # (a loop of two waypoints: both directions on the same line).
  - name: emil
    radius: 0.25
    route: [[2.0, 0.5], [10.0, 0.5]]
    loop: true
    speed: [0.6, 1.2]
    dwell: [0.5, 2.0]
  # Walks west along the north side and back.
  - name: fay
    radius: 0.25
    route: [[10.0, 1.7], [2.0, 1.7]]
    loop: true
    speed: [0.5, 1.1]
    dwell: [0.5, 2.0]

sensing:
  measurement_noise: 0.02

tasks:
  - {object: box_1, from: west, to: east}
  - {object: box_2, from: west, to: east}
  - {object: box_3, from: east, to: west}

planning:
  cell_size_m: 0.35
  heading_bins: 4
  primitive_time_s: 2.0
  speed_factor_m_s: 0.175
  learner: sarsa
  episode_max_steps: 5000

control:
  dt_s: 0.1
  horizon: 10

knowledge_base:
  enabled: true
