# Several agile robots under a process fault: the case study with three agile robots, partition
# (they meet and relay) against staggered (nobody waits), over Fast DDS, one OS process per
# robot, with the agile robot R5 (W3's collector) killed at t=2 (after it collected R3's
# bundle), at t=20 (after the exchange), or not at all. Partition makes the others wait for R5
# at the meeting until leave_by; staggered loses only what R5 carried (docs/agile.md, docs/design.md §3b).
#   mitl experiment deploy/experiments/agile_kill_launch.yaml --out OUT
# 2 strategies x 3 fault values x 2 seeds = 12 `mitl launch` runs, 2 at a time.
name: agile_kill_launch
scenarios: ../scenarios/three_agile.yaml
mode: launch
transport: fastdds
agile_strategy: [partition, staggered]
faults:
  kill: [none, R5@2, R5@20]
seeds: 2
jobs: 2
timeout_s: 120
