# expect: tests/data/bad/mdp_wrong_type.yaml:7:42: transitions[0].p: expected a number, got 'certain'
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
transitions:
  - {from: s0, action: right, to: s1, p: certain, reward: -1}
