# The case study over Fast DDS, one OS process per robot, with process faults: R3 killed at
# t=20, R1 stopped at t=10 for 3 s (beyond the world's 2 s deadline), both, or neither. How
# often do the other missions still hold, and how soon does the world drop the faulty robot?
#   mitl experiment deploy/experiments/kill_stall_launch.yaml --out OUT
# 2 x 2 fault values x 3 seeds = 12 `mitl launch` runs, 2 at a time, each on a DDS domain of its
# own (docs/experiment.md).
name: kill_stall_launch
scenarios: ../scenarios/paper_case_study.yaml
mode: launch
transport: fastdds
faults:
  kill: [none, R3@20]
  stall: [none, R1@10:3]
seeds: 3
jobs: 2
timeout_s: 120
