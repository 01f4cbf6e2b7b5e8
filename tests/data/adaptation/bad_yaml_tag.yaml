adaptation:
  components:
    sensor: pose_sensor
  modes:
    idle:
      components: [sensor]
      transitions:
        - {to: idle2, when: !plan_feasible}
    idle2:
      components: [sensor]
