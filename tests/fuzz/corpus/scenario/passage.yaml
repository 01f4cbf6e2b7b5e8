# The scripted passage (issue 5): a wall splits the room and leaves one
# 1.2 m passage. A person stands in it for 10 s, then walks away. The robot's
# first plan goes through the passage; near the person the MPC cannot follow
# it (infeasible), the replan with the person's cells blocked finds no way
# (no plan), the adaptation layer switches to `wait`, and once the person has
# left the way is clear: the robot resumes and does the delivery.
name: passage
duration_s: 120
seed: 7

map:
  size: [6.0, 4.0]
  resolution: 0.05
  border_walls: 0.1
  shapes:
    - {name: wall_south, type: rectangle, center: [3.0, 0.75], size: [0.2, 1.5]}
    - {name: wall_north, type: rectangle, center: [3.0, 3.35], size: [0.2, 1.3]}

places:
  start: {x: 1.0, y: 2.1, phi: 1.5707963267948966}
  shelf: {x: 5.0, y: 2.1, phi: 1.5707963267948966}
  desk: {x: 1.0, y: 3.0, phi: 0.0}

robot:
  radius: 0.3
  speed: [-0.2, 1.0]
  turn_rate: [-1.0, 1.0]
  slow_radius: 1.2
  start: {x: 1.0, y: 2.1, phi: 1.5707963267948966}

persons:
  - name: paul
    radius: 0.25
    route: [[3.0, 2.1], [4.6, 3.4]]
    loop: false
    speed: [0.6, 0.6]
    dwell: [10.0, 10.0]
    skip_probability: 0.0
    turn_back_probability: 0.0
    pace_change_mean_s: 0.0

sensing:
  measurement_noise: 0.01

tasks:
  - {object: box, from: shelf, to: desk}

planning:
  cell_size_m: 0.25
  heading_bins: 8
  primitive_time_s: 1.0
  speed_factor_m_s: 0.25
  learner: sarsa

control:
  dt_s: 0.1
  horizon: 10

knowledge_base:
  enabled: true

adaptation:
  components:
    sensor: robot_sensor
    tracker: person_tracker
    tasks: task_list
    planner: rl_planner
    mpc: mpc
    holder: hold_position
    kb: knowledge_base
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
  initial: deliver
  modes:
    deliver:
      components: [sensor, tracker, tasks, kb]
      transitions:
        - {to: done, when: "tasks_left == 0", priority: 100}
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
    done:
      components: [sensor, tasks]
