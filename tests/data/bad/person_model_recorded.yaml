# expect: tests/data/bad/person_model_recorded.yaml:15:50: persons[0].model: 'recorded' replays the tracks of a crowd: block; a persons: entry walks its route (one of: route, social_force, stop_and_go)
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
persons:
  - {name: rita, route: [[2, 2], [6, 2]], model: recorded}
crowd:
  tracks: ../crowd/square.csv
  transform: {x: 1.0, y: 1.0, theta: 0.0}
tasks:
  - {object: box, from: west, to: east}
executive:
  max_mission_s: 4
