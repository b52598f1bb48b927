#!/usr/bin/env bash
# Online tasks on the scale family (issue 21): for each arrival rate and agile configuration,
# `mitl generate --robots N --tasks poisson:RATE` over SEEDS seeds, `mitl sim`, and from each
# trace's `tasks` section (docs/trace.md): the share of tasks whose own part was taken, the share
# that hold by the Monitor, and the delivery latency of the requests they produced (delivered -
# taken_at, time units): median and p90 over all seeds. Prints one row per cell.
#
#   bench/online/online.sh [BUILD_DIR] [ROBOTS] [SEEDS] [RATES...]   (default: build 64 2 0.02 0.05 0.1)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
robots="${2:-64}"
seeds="${3:-2}"
shift $(($# < 3 ? $# : 3))
rates=("$@")
[[ ${#rates[@]} -gt 0 ]] || rates=(0.02 0.05 0.1)
mitl="$build/tools/mitl"
[[ -x "$mitl" ]] || { echo "online: $mitl not built" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf '%-6s %-14s %6s %7s %7s %6s %9s %9s %7s\n' rate agile tasks taken holds reqs lat_med lat_p90 wall_s
for rate in "${rates[@]}"; do
  for agile in "1" "4 staggered"; do
    set -- $agile
    k=$1 strategy=${2:-}
    traces=()
    start=$(date +%s.%N)
    for seed in $(seq 1 "$seeds"); do
      f="$work/r$rate-a$k-s$seed"
      "$mitl" generate --robots "$robots" --seed "$seed" --agile "$k" ${strategy:+--strategy $strategy} \
        --tasks "poisson:$rate" --out "$f.yaml" 2>/dev/null
      "$mitl" sim "$f.yaml" --out "$f" >/dev/null
      traces+=("$f/trace.json")
    done
    wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print (b - a) / '"$seeds"'}')
    python3 - "$rate" "$k${strategy:+ $strategy}" "$wall" "${traces[@]}" <<'PY'
import json, sys
rate, agile, wall, paths = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4:]
tasks = taken = holds = reqs = 0
lat = []
for p in paths:
    t = json.load(open(p))
    k = t["ticks_per_unit"]
    for x in t.get("tasks", []):
        tasks += 1
        taken += bool(x["accepted"])
        holds += bool(x.get("holds"))
        for r in x["requests"]:
            reqs += 1
            if r["delivered"] is not None:
                lat.append((r["delivered"] - x["taken_at"]) / k)
lat.sort()
q = lambda f: lat[min(len(lat) - 1, int(f * len(lat)))] if lat else float("nan")
pct = lambda n: 100.0 * n / tasks if tasks else float("nan")
undelivered = reqs - len(lat)
print(f"{rate:<6} {agile:<14} {tasks:6d} {pct(taken):6.1f}% {pct(holds):6.1f}% {reqs:6d} {q(0.5):9.1f} {q(0.9):9.1f} {wall:7.1f}"
      + (f"  ({undelivered} undelivered)" if undelivered else ""))
PY
  done
done
