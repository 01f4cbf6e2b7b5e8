# A shop front on a pavement, with the people who walked there: the UCY
# "zara01" recording (data/pedestrians/ucy_zara01.csv, Lerner et al. 2007;
# 148 persons over 360 s, up to 20 at once) replayed around the robot, as
# SocNavBench replays the ETH and UCY scenes. The people mostly walk along
# the pavement (the scene's x axis, between y 2 and 7 m of the recording);
# the robot carries parcels back and forth across that flow, between a place
# south of it and one north of it, four times.
#
# Frame: metres, origin at the map's lower-left corner. The map is the
# scene's extent (x -0.14 .. 15.48 m, y -0.37 .. 12.39 m in the recording's
# frame) with a 2 m margin on every side, open but for its border walls; the
# crowd's transform shifts the recording by the margin.
#
# The recorded persons are blind to the robot, as they were to a robot that
# was not there; each run replays its own stretch of the recording (the seed
# draws the start), so seeds are different moments of the same crowd.
name: plaza_zara
seed: 1

map:
  size: [19.65, 16.8]
  resolution: 0.05
  border_walls: 0.1

places:
  south: {x: 8.1, y: 1.0, yaw: -1.5707963267948966}  # south of the flow, facing south
  north: {x: 8.1, y: 12.0, yaw: 1.5707963267948966}  # north of the flow, facing north

robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 0.8
  start: {x: 8.1, y: 1.0, yaw: 1.5707963267948966}

crowd:
  tracks: ../data/pedestrians/ucy_zara01.csv
  frame_s: 0.4
  transform: {x: 2.14, y: 2.37, theta: 0.0}
  ids: all
  radius: 0.25

sensing:
  measurement_noise: 0.02

tasks:
  - {object: parcel_1, from: south, to: north}
  - {object: parcel_2, from: north, to: south}
  - {object: parcel_3, from: south, to: north}
  - {object: parcel_4, from: north, to: south}

planning:
  # 0.5 m cells on the open 19.65 m x 16.8 m floor: about 1300 cells x 4 headings.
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

executive:
  # Four crossings of about 11 m take about a minute at the robot's pace;
  # three minutes leave room to wait for gaps in the crowd, and the seeds
  # draw their start from the first 180 s of the 360 s recording.
  max_mission_s: 180
