# One heavy robot alone in one region, own terms only: no agile robot, so ticks_per_unit
# defaults to 1.
#
# Infeasible, and kept that way: the only shipped scenario whose mission fails. G[8,10] R1@(4,5)
# needs R1 on (4,5) from time 8 (tick 8), but (4,5) is 9 moves from the start (0,0) at one move
# per tick, so R1 arrives at tick 9 at the earliest. F[2,6] R1@W.7 alone is feasible (W.7 is
# reached at tick 4). What you should see:
#   mitl check deploy/scenarios/single_robot.yaml       -> "valid", exit 0 (check does not plan)
#   mitl plan deploy/scenarios/single_robot.yaml --robot R1
#     -> "R1: infeasible: term 1 (G[8,10] (4,5)) is 9 steps of 1 ticks from the start (0,0), too
#        far to make it in time.", exit 1
#   mitl sim deploy/scenarios/single_robot.yaml --out DIR
#     -> "R1: no solution (conflict: G[8,10] R1@(4,5))", "R1: VIOLATED" with both terms (with
#        no plan for the whole mission R1 stays at (0,0), so F[2,6] fails too),
#        "verdict: some mission does not hold", exit 1
# Tests load this file as it is (tests/unit/core/scenario_test.cpp, trace_reader_test.cpp,
# tests/unit/world/lookahead_test.cpp), and tests/fuzz/corpus/journal_fuzz/ holds its journal.
name: single-robot
map: |
  ......
  .##...
  ......
  ...#..
  ......
regions:
  W: {rows: [0, 4], cols: [0, 5]}   # W.7 is (1,3)
robots:
  R1:
    kind: heavy
    start: [0, 0]
    region: W
    sensing_radius: 1.5
    mission: "F[2,6] R1@W.7 & G[8,10] R1@(4,5)"
