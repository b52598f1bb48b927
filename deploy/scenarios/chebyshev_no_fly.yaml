# Chebyshev sensing, a ground-bound agile robot (flies: false) and explicit timing: six ticks
# per time unit, R2 is a slow robot that needs two time units per move.
name: chebyshev-no-fly
ticks_per_unit: 6
exchange: eager
map: |
  ......
  .#..#.
  ......
  ..##..
  ......
  #....#
sensing: {metric: chebyshev}
regions:
  North: {rows: [0, 2], cols: [0, 5]}
  South: {rows: [3, 5], cols: [0, 5]}
robots:
  R0: {kind: agile, start: [2, 2], sensing_radius: 1, hatch: 1, step_ticks: 1, flies: false}
  R1: {kind: heavy, start: [0, 0], region: North, sensing_radius: 1, step_ticks: 6,
       mission: "F[2,10] R1@North.9"}
  R2: {kind: heavy, start: [5, 4], region: South, sensing_radius: 2, step_ticks: 12,
       mission: "G[20,24] R2@(4,0)"}
