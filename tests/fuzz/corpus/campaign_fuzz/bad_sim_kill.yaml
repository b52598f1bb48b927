scenarios: s.yaml
mode: sim
faults:
  kill: R3@20
seeds: 2
