# expect: tests/data/bad/mdp_empty.yaml:1:1: an MDP file is a map with states, actions, start, goals, transitions

# nothing but comments
