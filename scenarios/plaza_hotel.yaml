# A tram stop in front of a hotel, with the people who walked there: the ETH
# "hotel" recording (data/pedestrians/eth_hotel.csv, Pellegrini et al. 2009;
# 389 persons over 722 s, up to 18 at once) replayed around the robot, as
# SocNavBench replays the ETH and UCY scenes. The people mostly walk along
# the scene's long side (its y axis); the robot carries parcels back and
# forth across that flow, between two places just outside the recorded
# extent, four times.
#
# Frame: metres, origin at the map's lower-left corner. The map is the
# scene's extent (x -3.25 .. 4.35 m, y -10.31 .. 4.31 m in the recording's
# frame) with a 2 m margin on every side, open but for its border walls; the
# crowd's transform shifts the recording by the margin.
#
# The recorded persons are blind to the robot, as they were to a robot that
# was not there; each run replays its own stretch of the recording (the seed
# draws the start), so seeds are different moments of the same crowd.
name: plaza_hotel
seed: 1

map:
  size: [11.6, 18.65]
  resolution: 0.05
  border_walls: 0.1

places:
  west: {x: 1.0, y: 9.3, yaw: 3.141592653589793}   # west of the flow, facing west
  east: {x: 10.6, y: 9.3, yaw: 0.0}                 # east of the flow, facing east

robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 0.8
  start: {x: 1.0, y: 9.3, yaw: 0.0}

crowd:
  tracks: ../data/pedestrians/eth_hotel.csv
  frame_s: 0.4
  transform: {x: 5.25, y: 12.31, theta: 0.0}
  ids: all
  radius: 0.25

sensing:
  measurement_noise: 0.02

tasks:
  - {object: parcel_1, from: west, to: east}
  - {object: parcel_2, from: east, to: west}
  - {object: parcel_3, from: west, to: east}
  - {object: parcel_4, from: east, to: west}

planning:
  # 0.5 m cells on the open 11.6 m x 18.65 m floor: about 870 cells x 4 headings.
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
  # Four crossings of about 10 m take about a minute at the robot's pace;
  # three minutes leave room to wait for gaps in the crowd, and the seeds
  # draw their start from the first 542 s of the 722 s recording.
  max_mission_s: 180
