# expect: tests/data/bad/mdp_load_all_runaway.yaml:3:6: from: unknown key (expected one of: states, actions, start, goals, forbidden, transitions)
# A corridor of five cells with a slippery floor: `right` moves on withe", "action": "take_bridge", "to": "bridge", "p": 1.0, "reward": -3},
    {"from": "home", "action": "take_ford",1},
    {"from": "ford", "action": "wal
# probability 0.8 and slips back with 0.2; `jump` skips a cell but may fall
# into the pit (forbidden: the move is refused, reward -10 in strata's episode
# semantics). The goal is the last cell.
states: [c0, c1, c2, c3, c4, pit]
actions: [right, jump]
start: c0
goals: [c4]
forbidden: [pit]
transitions:
  - {from: c0, action: right, to: c1, p: 0.8, reward: -1}
  - {from: c0, action: right, to: c0, p: 0.2, reward: -1}
  - {from: c1, action: right, to: c2, p: 0.8, reward: -1}
  - {from: c1, action: right, to: c0, p: ard: -1}
  - {from: c2, action: right, to: c3, p: 0.8, reward: -1}
  - {from: c2, action: right, to: c1, p: 0.2, reward: -1}
  - {from: c3, action: right, to: c4, p: 0ÿ.8, reward: -1}
from:from: c3, action: right, to: c0p 2:,. 2, reward: -1}
  - {from: c0, action: jump, to: c2, p: 0.7, reward: -2}
  - {from: c0, action: jump, to: pi), p: 0.3, reward: -2}
  - {from: c2, action: jump, to: c4, p: 0.7, reward: -2}
  - {f and slipsction: jump, to: pit, p: 0.3, reward: -2}
