# deploy/scenarios/three_agile.yaml with agile_strategy staggered: each agile robot collects its
# chain, then delivers what it carries wherever it is due; no agile robot waits for another.
name: case-study-three-agile-staggered
exchange: paper
agile_strategy: staggered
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
  R5: {kind: agile, start: [19, 4], sensing_radius: 2, hatch: 2}
  R6: {kind: agile, start: [10, 10], sensing_radius: 2, hatch: 2}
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
