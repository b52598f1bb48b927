# The paper's Fig. 6 redone from raw data (docs/fig6.md, docs/experiment.md):
# planning time of the decentralized method (Alg. 1 per robot, with all its syntheses) and of
# the centralized baseline, for 2 and 4 heavy robots on work regions of 3x2 to 10x10 cells
# without obstacles, 50 random missions per size in the style of the case study
# (`mitl generate --style paper --robots N --region-size RxC --seed S`, seeds 1..50).
#
# The centralized deadline is 10 s so that the whole campaign (600 runs) stays under ~25
# minutes on a 2-core machine with --jobs 2 (it took 877 s on the project's 2-core VM): with 2 robots the baseline answers in milliseconds
# at every size, with 4 robots it needs seconds from 3x2 on and mostly runs out of time from
# 4x3 on (the paper's own centralized planner did not finish 5x5 and 10x10 with 2 robots).
name: fig6
mode: planning
robots: [2, 4]
region_sizes: [3x2, 3x3, 4x3, 4x4, 5x5, 10x10]
instances: 50
seed: 1
central_deadline_s: 10
jobs: 2
