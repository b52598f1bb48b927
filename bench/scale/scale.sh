#!/usr/bin/env bash
# Scale benchmark of issue 11: for each number of heavy robots, `mitl generate` writes the
# scenario family of core/include/mitl/model/scenario_generator.hpp (8x8 regions in snake order,
# collaborative windows after t_total) and `mitl sim` runs it in one process. Prints per size:
#   heavy     heavy robots (the roster has one agile robot more)
#   grid      cells
#   ticks     ticks of the run (the scenario's default end tick)
#   rounds    the trace's run.rounds, "-" when the trace has none
#   wall_s    wall time of the whole `mitl sim` process (loading, run, trace writing)
#   loop_s    the trace's run.wall_s: the run alone, as `mitl sim` times it
#   ns_rt     cost per robot-tick: loop_s / ((heavy + 1) * ticks), in nanoseconds
#   rss_mb    peak RSS of the `mitl sim` process (/usr/bin/time)
#   trace_mb  size of trace.json
# A size stops the series when it fails (its log is printed) or when the previous size took
# longer than --budget seconds (the next one would take several times as long).
#
#   bench/scale/scale.sh [--build DIR] [--max N] [--sizes "4 16 ..."] [--budget S]
#                        [--obstacles D] [--seed S] [--keep DIR] [-- EXTRA mitl generate OPTIONS]
# Defaults: --build build, --max 256, sizes 4 16 32 64 128 256 512 1024, --budget 120,
# obstacles 0, seed 1, a temporary directory removed at the end.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build"
max=256
sizes="4 16 32 64 128 256 512 1024"
budget=120
obstacles=0
seed=1
keep=""
extra=()
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --max) max="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --budget) budget="$2"; shift 2 ;;
    --obstacles) obstacles="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage ;;
    *) echo "scale.sh: unknown option $1" >&2; usage ;;
  esac
done
[[ "$max" =~ ^[0-9]+$ ]] || { echo "scale.sh: --max must be a number, got $max" >&2; exit 2; }
mitl="$build/tools/mitl"
[[ -x "$mitl" ]] || { echo "scale.sh: $mitl not built (cmake --build $build --target mitl)" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "scale.sh: /usr/bin/time is needed for the peak RSS (apt-get install time)" >&2; exit 2; }
if [[ -n "$keep" ]]; then
  out="$keep"
  mkdir -p "$out"
else
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi

# The run object is the trace's last one: read only the tail of a possibly large file.
run_field() { tail -c 4096 "$2" | { grep -o "\"$1\": *[0-9.e+-]*" || true; } | tail -1 | sed 's/.*: *//'; }

printf '%6s %8s %9s %9s %9s %9s %8s %8s %9s\n' heavy grid ticks rounds wall_s loop_s ns_rt rss_mb trace_mb
for n in $sizes; do
  (( n <= max )) || break
  dir="$out/n$n"
  mkdir -p "$dir"
  "$mitl" generate --robots "$n" --obstacles "$obstacles" --seed "$seed" --out "$dir/scenario.yaml" "${extra[@]}" \
    2>"$dir/generate.log" || { echo "scale.sh: generate failed for $n robots:" >&2; cat "$dir/generate.log" >&2; exit 1; }
  ticks=$(grep -o 'run of [0-9]* ticks' "$dir/generate.log" | awk '{print $3}')
  grid=$(grep -o 'on a [0-9]*x[0-9]* grid' "$dir/generate.log" | awk '{print $3}')
  rc=0
  /usr/bin/time -f '%e %M' -o "$dir/time" "$mitl" sim "$dir/scenario.yaml" --out "$dir" >"$dir/sim.log" 2>&1 || rc=$?
  # `mitl sim` exits 1 when a mission is violated: still a measurement, but say so.
  if (( rc != 0 && rc != 1 )); then
    echo "scale.sh: mitl sim failed for $n robots (exit $rc):" >&2
    tail -20 "$dir/sim.log" >&2
    exit 1
  fi
  read -r wall rss_kb < <(tail -1 "$dir/time")
  trace="$dir/trace.json"
  loop=$(run_field wall_s "$trace")
  rounds=$(run_field rounds "$trace")
  bytes=$(stat -c %s "$trace")
  awk -v n="$n" -v grid="$grid" -v ticks="$ticks" -v rounds="${rounds:--}" -v wall="$wall" -v loop="${loop:-$wall}" \
      -v rss="$rss_kb" -v bytes="$bytes" -v bad="$rc" 'BEGIN {
    printf "%6d %8s %9d %9s %9.2f %9.2f %8.1f %8.1f %9.2f%s\n", n, grid, ticks, rounds, wall, loop,
           loop * 1e9 / ((n + 1) * ticks), rss / 1024, bytes / 1e6, bad ? "  (some mission violated)" : "" }'
  [[ -z "$keep" ]] && rm -f "$trace"
  if awk -v w="$wall" -v b="$budget" 'BEGIN {exit !(w > b)}'; then
    echo "scale.sh: $n robots took ${wall}s > --budget ${budget}s; larger sizes skipped" >&2
    break
  fi
done
