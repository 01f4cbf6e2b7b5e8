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

# The adaptation layer (SPEC §1.1): the components of the nested feedback
# loop (types from the executive's registry, src/strata/executive/components.h),
# the channels between their ports, and the mode switch diagram. `drive` plans
# and tracks the plan by MPC; when the planning layer finds no plan (control
# reported the way blocked and the replan failed) the robot waits at a safe
# spot until the way is clear; `handle` stands for a pick or a place;
# `yield` (from any of them, when a walking person's forecast over
# executive.evade_horizon_s reaches the robot's spot) steps out of the
# person's way by a long-horizon escape (executive/evasion.h) and drives on
# once the threat is gone and the way is clear. `blind` (no person
# measurements for 0.3 s: the tracker's constant-velocity coasting errs by
# a·t²/2 < 0.1 m for a pedestrian's 2 m/s², the person margin) brakes to
# rest and waits once the persons are seen again. The
# planner's and the MPC's algorithms default to planning.learner and
# control.solver (write `planner: q-learning` in a mode to pin one).
adaptation:
  components:
    sensor: robot_sensor
    tracker: person_tracker
    tasks: task_list
    planner: rl_planner
    mpc: mpc
    holder: hold_position
    evader: evade_persons
    kb: knowledge_base
    braker: brake
  channels:
    - {id: pose_tracker, from: sensor.pose, to: tracker.pose}
    - {id: persons, from: sensor.persons, to: tracker.persons}
    - {id: pose_tasks, from: sensor.pose, to: tasks.pose}
    - {id: pose_planner, from: sensor.pose, to: planner.pose}
    - {id: goal, from: tasks.goal, to: planner.goal}
    - {id: tracks_planner, from: tracker.tracks, to: planner.tracks}
    - {id: pose_mpc, from: sensor.pose, to: mpc.pose}
    - {id: tracks_mpc, from: tracker.tracks, to: mpc.tracks}
    - {id: reference, from: planner.reference, to: mpc.reference}
    - {id: feasibility, from: mpc.command, to: planner.mpc, delayed: true}
    - {id: pose_holder, from: sensor.pose, to: holder.pose}
    - {id: tracks_holder, from: tracker.tracks, to: holder.tracks}
    - {id: pose_evader, from: sensor.pose, to: evader.pose}
    - {id: tracks_evader, from: tracker.tracks, to: evader.tracks}
    - {id: forecasts_mpc, from: tracker.forecasts, to: mpc.forecasts}
    - {id: velocity_mpc, from: sensor.velocity, to: mpc.velocity}
    - {id: forecasts_holder, from: tracker.forecasts, to: holder.forecasts}
    - {id: velocity_holder, from: sensor.velocity, to: holder.velocity}
    - {id: forecasts_evader, from: tracker.forecasts, to: evader.forecasts}
    - {id: velocity_evader, from: sensor.velocity, to: evader.velocity}
  initial: deliver
  modes:
    deliver:
      components: [sensor, tracker, tasks, kb]
      transitions:
        - {to: done, when: "tasks_left == 0", priority: 100}
        - {to: yield, when: "person_threat", priority: 20}
        # Blind (no person measurements, faults.h): the tracker coasts for
        # 0.3 s, in which constant velocity errs by a·t²/2 < 0.1 m for a
        # pedestrian's 2 m/s² (the person margin); then brake to rest.
        - {to: blind, when: "blind_s > 0.25", priority: 90}
      modes:
        drive:
          components: [planner, mpc]
          transitions:
            - {to: wait, when: "!plan_feasible", priority: 10}
            - {to: handle, when: "goal_reached"}
        handle:
          components: [holder]
          transitions:
            - {to: drive, when: "!goal_reached"}
        wait:
          components: [holder]
          transitions:
            - {to: drive, when: "time_in_mode_s >= 1 && way_clear"}
        yield:
          components: [evader]
          transitions:
            - {to: handle, when: "goal_reached && !person_threat", priority: 5}
            - {to: drive, when: "time_in_mode_s >= 1 && !person_threat && way_clear"}
    blind:
      components: [sensor, tracker, tasks, kb, braker]
      transitions:
        - {to: wait, when: "blind_s == 0"}
    done:
      components: [sensor, tasks]
