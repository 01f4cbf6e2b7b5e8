# `plan_feasible` comes from the planner, which `wait` does not run.
adaptation:
  components:
    sensor: pose_sensor
    planner: {type: rl_planner}
    holder: hold_position
  channels:
    - {id: pose_planner, from: sensor.pose, to: planner.pose}
    - {id: pose_holder, from: sensor.pose, to: holder.pose}
  modes:
    drive:
      components: [sensor, planner]
      transitions:
        - {to: wait, when: "!plan_feasible"}
    wait:
      components: [sensor, holder]
      transitions:
        - {to: drive, when: "plan_feasible && time_in_mode_s > 1"}
