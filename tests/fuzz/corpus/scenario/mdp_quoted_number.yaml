# expect: tests/data/bad/mdp_quoted_number.yaml:8:42: transitions[1].p: expected a number, got the string "1.0"
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
transitions:
  - {from: s0, action: right, to: s1, p: 1.0, reward: -1}
  - {from: s1, action: right, to: s2, p: "1.0", reward: -1}
