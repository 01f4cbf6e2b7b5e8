# expect: tests/data/bad/mdp_unknown_key.yaml:5:1: goal: unknown key (expected one of: states, actions, start, goals, forbidden, transitions)
states: [s0, s1, s2]
actions: [left, right]
start: s0
goal: [s2]
transitions:
  - {from: s0, action: right, to: s1, p: 1.0, reward: -1}
