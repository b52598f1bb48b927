#!/usr/bin/env bash
# The DDS numbers of the paper case study, measured in one run so that they can be compared:
# N times (alternating, so that machine load hits both alike)
#   - `mitl launch` of the case study: wall time including discovery (what a user waits for),
#     discovery, round median and p99 over the rounds held (trace.json's "run"), peak RSS per process;
#   - a raw Fast DDS ping-pong between two processes with the same QoS (64 B median).
# Prints each run and the medians, and the ratio round median / ping-pong median.
#
#   bench/dds/case_study_dds.sh [BUILD_DIR] [RUNS]     (default: build, 5)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
runs="${2:-5}"
mitl="$build/tools/mitl"
pingpong="$build/bench/dds/dds_pingpong"
scenario="$root/deploy/scenarios/paper_case_study.yaml"
for exe in "$mitl" "$pingpong"; do
  [[ -x "$exe" ]] || { echo "case_study_dds: $exe not built (cmake --build $build)" >&2; exit 2; }
done
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
domain="${MITL_BENCH_DOMAIN:-91}"

field() { grep -o "\"$1\": [0-9.e+-]*" "$2" | head -1 | awk '{print $2}'; }
median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "nan"; else print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }

printf '%-4s %9s %12s %11s %10s %10s %9s\n' run wall_s discovery_s round_med_us round_p99_us pingpong_us ratio
: >"$out/rows"
for i in $(seq 1 "$runs"); do
  start=$(date +%s.%N)
  "$mitl" launch "$scenario" --out "$out/run$i" --domain "$domain" >"$out/launch$i.log" 2>&1 ||
    { echo "case_study_dds: launch failed, see below" >&2; cat "$out/launch$i.log" >&2; exit 1; }
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
  trace="$out/run$i/trace.json"
  disc=$(field discovery_s "$trace")
  med=$(field round_us_median "$trace")
  p99=$(field round_us_p99 "$trace")
  pp=$("$pingpong" --count 1000 --domain "$((domain + 1))" 2>/dev/null | awk '$2 == "B" && $1 == 64 {print $3}')
  ratio=$(awk -v a="$med" -v b="$pp" 'BEGIN {print a / b}')
  printf '%-4s %9.3f %12.3f %11.1f %12.1f %10.1f %9.2f\n' "$i" "$wall" "$disc" "$med" "$p99" "$pp" "$ratio"
  echo "$wall $disc $med $p99 $pp $ratio" >>"$out/rows"
  rss=$(grep -h "peak RSS" "$out/launch$i.log" | head -1 || true)
done
col() { awk -v c="$1" '{print $c}' "$out/rows" | median; }
printf '%-4s %9.3f %12.3f %11.1f %12.1f %10.1f %9.2f\n' med "$(col 1)" "$(col 2)" "$(col 3)" "$(col 4)" "$(col 5)" "$(col 6)"
[[ -n "${rss:-}" ]] && echo "last run: $rss"
echo "(machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg))"
