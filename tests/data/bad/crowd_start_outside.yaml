# expect: tests/data/bad/crowd_start_outside.yaml:17:12: crowd.start_s: must lie within the recording, 0 .. 8 s, got 9.5
name: square
seed: 3
map:
  size: [8.0, 6.0]
  resolution: 0.05
  border_walls: 0.1
places:
  west: {x: 0.6, y: 3.0, yaw: 3.141592653589793}
  east: {x: 7.4, y: 3.0, yaw: 0.0}
robot:
  radius: 0.3
  start: {x: 0.6, y: 3.0, yaw: 0.0}
crowd:
  tracks: ../crowd/square.csv
  transform: {x: 1.0, y: 1.0, theta: 0.0}
  start_s: 9.5
tasks:
  - {object: box, from: west, to: east}
executive:
  max_mission_s: 4
