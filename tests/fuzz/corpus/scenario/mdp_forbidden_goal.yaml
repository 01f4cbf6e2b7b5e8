# expect: tests/data/bad/mdp_forbidden_goal.yaml:6:17: forbidden[1]: 's2' is also a goal
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
forbidden: [s1, s2]
transitions:
  - {from: s0, action: right, to: s1, p: 1.0, reward: -1}
  - {from: s1, action: right, to: s2, p: 1.0, reward: -1}
