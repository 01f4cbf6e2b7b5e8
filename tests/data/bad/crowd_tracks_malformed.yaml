# expect: tests/data/bad/tracks_too_fast.csv:5: position: person 1 moves 2.00 m from frame 1 (line 4) in 0.40 s: 5.00 m/s, faster than max_speed_mps 3.00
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
  tracks: tracks_too_fast.csv
  transform: {x: 1.0, y: 1.0, theta: 0.0}
tasks:
  - {object: box, from: west, to: east}
executive:
  max_mission_s: 4
