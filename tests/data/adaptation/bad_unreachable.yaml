# `parked` has no incoming transition.
adaptation:
  components:
    sensor: pose_sensor
    tracker: person_tracker
  channels:
    - {id: pose, from: sensor.pose, to: tracker.pose}
  modes:
    watch:
      components: [sensor, tracker]
      transitions:
        - {to: alarm, when: "min_person_distance < 0.5"}
    alarm:
      components: [sensor, tracker]
      transitions:
        - {to: watch, when: "way_clear"}
    parked:
      components: [sensor]
