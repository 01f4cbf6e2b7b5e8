# expect: tests/data/bad/mdp_unknown_state.yaml:8:35: transitions[1].to: unknown state 's9'
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
transitions:
  - {from: s0, action: right, to: s1, p: 1.0, reward: -1}
  - {from: s1, action: right, to: s9, p: 1.0, reward: -1}
