# expect: tests/data/bad/mdp_forbidden_start.yaml:6:13: forbidden[0]: 's0' is the start state
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
forbidden: [s0]
transitions:
  - {from: s0, action: right, to: s1, p: 1.0, reward: -1}
  - {from: s1, action: right, to: s2, p: 1.0, reward: -1}
