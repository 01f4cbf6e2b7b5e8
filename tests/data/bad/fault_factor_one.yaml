# expect: tests/data/bad/fault_factor_one.yaml:28:56: faults[0].factor: must be in (1, 100], got 1
name: room
duration_s: 30
seed: 4
map:
  size: [6.0, 4.0]
  resolution: 0.05
  border_walls: 0.1
  shapes:
    - {name: table, type: rectangle, center: [3.0, 2.0], size: [1.2, 0.8]}
places:
  table: {x: 3.0, y: 1.1, phi: 0.0}
  shelf: {x: 5.0, y: 3.0, yaw: 0.0}
robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 1.2
  start: {x: 1.0, y: 1.0, phi: 0.0}
persons:
  - name: anna
    route: [[1.0, 3.4], [5.0, 3.2]]
    speed: [0.4, 1.0]
    dwell: [0.0, 2.0]
tasks:
  - {object: cup, from: shelf, to: table}
faults:
  - {kind: slow_tick, at_s: 50, duration_s: 2, factor: 1}
