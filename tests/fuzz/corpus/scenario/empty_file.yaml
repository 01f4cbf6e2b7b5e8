# expect: tests/data/bad/empty_file.yaml:1:1: scenario: expected a map, got nothing
