# expect: tests/data/bad/root_is_a_list.yaml:2:1: scenario: expected a map, got a list
- name: room
- duration_s: 30
