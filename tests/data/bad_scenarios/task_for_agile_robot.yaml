name: bad
ticks_per_unit: 2
map: |
  ....
  .#..
  ....
  ....
regions:
  A: {rows: [0, 3], cols: [0, 1]}
  B: {rows: [0, 3], cols: [2, 3]}
robots:
  R0: {kind: agile, start: [0, 0], sensing_radius: 2, hatch: 1}
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
  R2: {kind: heavy, start: [3, 3], region: B, sensing_radius: 1}
horizon: 20
tasks:
  - {at: 3, robot: R0, mission: "F[5,6] R1@(0,1)"}
