# The paper's case study 1 (paper_case_study.yaml: missions of Table I) with online tasks that
# arrive after the original exchange has ended (t = 15.3): the agile robot keeps making rounds
# until the horizon (continual exchange, docs/design.md "Online tasks") and carries what the
# tasks ask of other robots. Every task's own part is accepted, every request it produces is
# delivered in time, and every mission and task holds.
# ticks_per_unit is left out on purpose: Eq. (8) as published derives it,
# (2 N_x + h_a) / (2 r0 - h_a) = (20 + 2) / (4 - 2) = 11 agile moves per heavy move.
name: case-study-online
exchange: paper
map: |
  ....................
  ................#...
  #.............##..#.
  #......#...#........
  .....#..##..........
  #...#...............
  .........#..........
  ....#.............#.
  .#..................
  .........#..........
  .......#........#..#
  .#...............#.#
  ..#....#........#...
  .................###
  #..##...............
  ......#.............
  ............##......
  #........#..#......#
  #...................
  .........##......#..
regions:
  W1: {rows: [0, 9], cols: [0, 9]}
  W2: {rows: [0, 9], cols: [10, 19]}
  W3: {rows: [10, 19], cols: [10, 19]}
  W4: {rows: [10, 19], cols: [0, 9]}
sensing: {metric: euclidean}
robots:
  R0: {kind: agile, start: [0, 4], sensing_radius: 2, hatch: 2}
  R1:
    kind: heavy
    start: [0, 0]
    region: W1
    sensing_radius: 1
    mission: "G[7,10] R1@W1.13 & F[50,55] (R1@W1.15 & R4@W1.15)"
  R2:
    kind: heavy
    start: [0, 19]
    region: W2
    sensing_radius: 1
    mission: "G[12,15] R2@W2.4 & G[30,35] R2@W2.8 & G[67,70] R1@W2.15"
  R3:
    kind: heavy
    start: [19, 19]
    region: W3
    sensing_radius: 1
    mission: "F[8,12] R3@W3.43 & G[25,28] R3@W3.75 & G[60,65] (R3@W3.55 & R2@W3.55)"
  R4:
    kind: heavy
    start: [19, 0]
    region: W4
    sensing_radius: 1
    mission: "F[14,30] R4@W4.57 & F[25,30] R4@W4.72"
horizon: 250
tasks:
  - {at: 20, robot: R4, mission: "F[60,70] R4@W4.30 & F[100,115] R2@W2.12"}
  - {at: 30, robot: R2, mission: "G[80,82] R2@W2.40"}
  - {at: 45, robot: R3, mission: "F[120,140] R1@W1.20 & G[90,95] R3@W3.30"}
  - {at: 70, robot: R1, mission: "G[150,152] R1@W1.5 & F[160,180] R3@W3.60"}
