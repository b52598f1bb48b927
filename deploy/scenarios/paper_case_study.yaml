# Case study 1 of "Decentralized Multi-agent Coordination under MITL Specifications and
# Communication Constraints": search and rescue on a 20x20 grid, four heavy-duty robots R1..R4
# (one per work region) and one agile robot R0. Data from shared/reference/case_study_1.json.
# ticks_per_unit is left out on purpose: Eq. (8) as published derives it,
# (2 N_x + h_a) / (2 r0 - h_a) = (20 + 2) / (4 - 2) = 11 agile moves per heavy move.
name: paper-case-study-1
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
