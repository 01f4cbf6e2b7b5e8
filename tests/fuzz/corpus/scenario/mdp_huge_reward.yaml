# expect: tests/data/bad/mdp_huge_reward.yaml:8:55: transitions[1].reward: must lie in [-1e9, 1e9] so that returns stay finite
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
transitions:
  - {from: s0, action: right, to: s1, p: 1.0, reward: -1}
  - {from: s1, action: right, to: s2, p: 1.0, reward: -1e308}
