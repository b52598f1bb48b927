#!/usr/bin/env python3
"""Writes a scenario with ROBOTS heavy robots and no agile robot, for discovery measurements
(bench/dds/discovery.sh): one 5x5 work region per robot, regions on a grid as square as
possible, each robot with one own term (reach the opposite corner of its region within 20
time units). The run is 21 ticks long, so a launch's time is mostly discovery.

A stand-in until `mitl generate` exists; the missions are trivial on purpose.

usage: grid_scenario.py ROBOTS > scenario.yaml
"""
import math
import sys

SIDE = 5  # cells per region side


def main() -> int:
    if len(sys.argv) != 2 or not sys.argv[1].isdigit() or not 1 <= int(sys.argv[1]) <= 1000:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    n = int(sys.argv[1])
    cols = math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    out = [f"# {n} heavy robots, one per 5x5 region; written by bench/dds/grid_scenario.py",
           f"name: grid-{n}", "ticks_per_unit: 1", "map: |"]
    out += ["  " + "." * (cols * SIDE)] * (rows * SIDE)
    # Regions must partition the grid: the cells of the last row of regions without a robot
    # still belong to a region (a spare one, no robot).
    out.append("regions:")
    for k in range(rows * cols):
        r, c = divmod(k, cols)
        out.append(f"  W{k + 1}: {{rows: [{r * SIDE}, {r * SIDE + SIDE - 1}], cols: [{c * SIDE}, {c * SIDE + SIDE - 1}]}}")
    out.append("robots:")
    for k in range(n):
        r, c = divmod(k, cols)
        r0, c0 = r * SIDE, c * SIDE
        out += [f"  R{k + 1}:", "    kind: heavy", f"    start: [{r0}, {c0}]", f"    region: W{k + 1}",
                "    sensing_radius: 1",
                f'    mission: "F[0,20] R{k + 1}@({r0 + SIDE - 1},{c0 + SIDE - 1})"']
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
