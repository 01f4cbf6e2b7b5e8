# A mode switch diagram in the shape of the kitchen mission (used by
# src/strata/adaptation/test). Component types come from the test registry.
adaptation:
  components:
    sensor: pose_sensor
    tracker: person_tracker
    planner: {type: rl_planner, algorithm: sarsa}
    mpc: {type: mpc, algorithm: native}
    holder: hold_position
    kb: knowledge_base
    tasks: task_list
  channels:
    - {id: pose_tracker, from: sensor.pose, to: tracker.pose}
    - {id: pose_planner, from: sensor.pose, to: planner.pose}
    - {id: pose_mpc, from: sensor.pose, to: mpc.pose}
    - {id: pose_holder, from: sensor.pose, to: holder.pose}
    - {id: tracks_planner, from: tracker.tracks, to: planner.tracks}
    - {id: tracks_mpc, from: tracker.tracks, to: mpc.tracks}
    - {id: reference, from: planner.reference, to: mpc.reference}
    - {id: feasibility, from: mpc.result, to: planner.mpc, delayed: true}
  initial: deliver
  modes:
    deliver:
      description: carry the objects to the table
      components: [sensor, tracker, kb, tasks]
      initial: drive
      transitions:
        - {to: done, when: "tasks_left == 0", priority: 100}
      modes:
        drive:
          components: [planner: sarsa, mpc: native]
          transitions:
            - {to: wait, when: "!plan_feasible", priority: 10}
            - {to: careful, when: "min_person_distance < 1.0"}
        careful:
          components: [planner, mpc: ipopt]
          transitions:
            - {to: wait, when: "!plan_feasible", priority: 10}
            - {to: drive, when: "min_person_distance > 1.5"}
        wait:
          components: [holder]
          transitions:
            - {to: drive, when: "time_in_mode_s >= 2 && way_clear"}
    done:
      components: [sensor]
