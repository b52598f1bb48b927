# Three hosts for the paper's case study (deploy/scenarios/paper_case_study.yaml), the layout of
# tests/netns/netns_test.cpp: the world alone, the agile robot R0 with R1, and R2..R4 together.
#   mitl launch deploy/scenarios/paper_case_study.yaml --out /tmp/hosts \
#     --hosts deploy/hosts/three_hosts.yaml --fault partition:c@5:4
# `mitl launch --hosts` (as root) makes one network namespace per host with eth0 on the subnet,
# joins them through a Linux bridge in a namespace of its own, starts every process in its
# host's namespace and deletes it all afterwards. Processes on one host still talk over UDP.
network: netns
subnet: 10.77.0.0/24
# Paths relative to this file: UDPv4 only, no shared memory (there is none between hosts).
fastdds_profile: ../dds/udp_only.xml
cyclone_config: ../dds/cyclone_hosts.xml
hosts:
  a:
    address: 10.77.0.1
    processes: [world]
  b:
    address: 10.77.0.2
    processes: [R0, R1]
  c:
    address: 10.77.0.3
    processes: [R2, R3, R4]
