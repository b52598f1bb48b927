name: bad
map: |
  ....
  .#..
  ....
  ....
regions:
  A: {rows: [0, 3], cols: [0, 1]}
  B: {rows: [0, 3], cols: [2, 3]}
robots:
  R0: {kind: agile, start: [0, 0], sensing_radius: 2, hatch: 1, regions: [A]}
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
  R2: {kind: heavy, start: [3, 3], region: B, sensing_radius: 1}
  R3: {kind: agile, start: [0, 1], sensing_radius: 2, hatch: 1, regions: [B, B]}
