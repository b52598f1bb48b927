# The paper's case study under radio loss: how often does every mission still hold, and how long
# does the request exchange take, as the world drops 0 .. 50% of the messages?
#   mitl experiment deploy/experiments/loss_sweep.yaml --out OUT
# 6 loss values x 30 seeds = 180 `mitl sim` runs (docs/experiment.md).
name: loss_sweep
scenarios: ../scenarios/paper_case_study.yaml
mode: sim
exchange: paper
faults:
  loss: [0, 0.1, 0.2, 0.3, 0.4, 0.5]
seeds: 30
