name: bad
map: |
  ....
  .#..
  ....
  ....
regions:
  A: {rows: [0, 3], cols: [0, 1]}
  B: {rows: [0, 3], cols: [2, 3]}
robots: {}
