# expect: tests/data/bad/mdp_second_document.yaml:9:1: an MDP file holds one document, this is a second
states: [s0, s1, s2]
actions: [left, right]
start: s0
goals: [s2]
transitions:
  - {from: s0, action: right, to: s1, p: 1.0, reward: -1}
  - {from: s1, action: right, to: s2, p: 1.0, reward: -1}
---
states: [t0]
