# Online tasks on the 64-robot scale family (issue 21): the share of tasks that hold and the
# delivery latency of their requests against the arrival rate, with one agile robot and with
# four (staggered). Each run draws its tasks for the scenario from its seed (`mitl sim
# --arrivals poisson:RATE`, docs/experiment.md). The two scenarios are `mitl generate --robots
# 64 --seed 1 --agile 1` and `... --agile 4 --strategy staggered` (names set with --name).
#   mitl experiment deploy/experiments/online_arrivals.yaml --out /tmp/online   # 12 sim runs
name: online_arrivals
scenarios: [scenarios/family64_agile1.yaml, scenarios/family64_agile4.yaml]
mode: sim
arrivals: [0.02, 0.05, 0.1]
seeds: 2
