# Two heavy robots in two 8x4 work regions and an agile messenger. R1 asks R2 to visit A.10
# (a collab request); R2's last term is an F-meet with R1 at B.12. Eq. (8) as published derives
# ticks_per_unit = (2 * 4 + 2) / (2 * 2 - 2) = 5.
name: two-robots-small
map: |
  ........
  .#....#.
  ........
  ...##...
  ........
  .#....#.
  ........
  ........
regions:
  A: {rows: [0, 7], cols: [0, 3]}   # A.10 is (2,3)
  B: {rows: [0, 7], cols: [4, 7]}   # B.4 is (1,4), B.12 is (3,6)
cells:
  DOCK: [6, 2]
robots:
  R0: {kind: agile, start: [0, 1], sensing_radius: 2, hatch: 2}
  R1:
    kind: heavy
    start: [0, 0]
    region: A
    sensing_radius: 1
    mission: "F[3,12] R1@DOCK & G[40,42] R2@A.10"
  R2:
    kind: heavy
    start: [7, 7]
    region: B
    sensing_radius: 1
    mission: "G[10,12] R2@B.4 & F[50,60] (R2@B.12 & R1@B.12)"
