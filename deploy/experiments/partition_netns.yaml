# The case study across three hosts (network namespaces made by `mitl launch --hosts`, root
# only) with network faults realised by nftables in the hosts' namespaces: host c (R2..R4) cut
# off at t=5 for 4 s of wall time, 5 % packet loss in and out of host b (R0, R1), both, or
# neither. The partition outlasts the world's 2 s deadline, so its robots are dropped and exit by
# themselves once it heals; the loss is repaired by the reliable QoS (docs/experiment.md).
#   sudo mitl experiment deploy/experiments/partition_netns.yaml --out OUT
# 2 x 2 fault values x 3 seeds = 12 `mitl launch --hosts` runs, one at a time (each run has its
# own namespaces and DDS domain; two at once would also work, but 2 cores share 12 processes).
name: partition_netns
scenarios: ../scenarios/paper_case_study.yaml
mode: launch
transport: fastdds
hosts: ../hosts/three_hosts.yaml
faults:
  partition: [none, c@5:4]
  netloss: [none, b:0.05]
seeds: 3
jobs: 1
timeout_s: 120
