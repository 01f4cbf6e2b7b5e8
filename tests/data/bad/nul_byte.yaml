# expect: tests/data/bad/nul_byte.yaml:3:7: control character 0x01 is not allowed in YAML (only tab, line feed and carriage return are)
name: kitchen
seed: 
