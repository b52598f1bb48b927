# One heavy robot alone in one region, own terms only: no agile robot, so ticks_per_unit
# defaults to 1.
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
