# Kill against restart (issue 19): the case study over Fast DDS and over Cyclone, one OS process
# per robot, with a heavy robot (R3 at t=20), the agile robot (R0 at t=5) or the world (at t=30)
# killed, or killed and started again 1 s later as a new process: a robot's new process is pinned
# and caught up by the world (waiting up to 10 s), a new world resumes from its predecessor's
# journal. A killed robot is dropped and its mission fails; a killed world leaves its journal,
# from which the trace is rebuilt (the terms still open are undecided); a restarted process
# leaves the run as it was without the fault.
#   mitl experiment deploy/experiments/restart_launch.yaml --out OUT
# 4 kill values x 4 restart values (every pair: a kill of R3 with a restart of the world, too)
# x 2 transports = 32 `mitl launch` runs, 2 at a time.
name: restart_launch
scenarios: ../scenarios/paper_case_study.yaml
mode: launch
transport: [fastdds, cyclone]
faults:
  kill: [none, R3@20, R0@5, world@30]
  restart: [none, R3@20:1, R0@5:1, world@30:1]
seeds: 1
jobs: 2
timeout_s: 180
