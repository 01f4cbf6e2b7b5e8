# expect: tests/data/bad/mdp_probabilities.yaml:7:5: transitions[0].p: probabilities of (s0, right) sum to 0.9, not 1
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
transitions:
  - {from: s0, action: right, to: s1, p: 0.6, reward: -1}
  - {from: s0, action: right, to: s0, p: 0.3, reward: -1}
  - {from: s1, action: right, to: s2, p: 1.0, reward: -1}
