#!/usr/bin/env bash
# What the run journal (DIR/run.mcap) costs a DDS round: N pairs of `mitl launch` of the case
# study with --lookahead off (781 rounds of six processes), with and without the journal, in
# turn so that machine load hits both alike; prints each run's round median and p99 (the
# trace's run.round_us_median / round_us_p99) and the medians and the ratio with / without.
#
#   bench/dds/journal_overhead.sh [BUILD_DIR] [PAIRS]     (default: build, 5)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
pairs="${2:-5}"
mitl="$build/tools/mitl"
[[ -x "$mitl" ]] || { echo "journal_overhead: $mitl not built" >&2; exit 2; }
scenario="$root/deploy/scenarios/paper_case_study.yaml"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
domain="${MITL_BENCH_DOMAIN:-93}"
field() { grep -o "\"$1\": [0-9.e+-]*" "$2" | head -1 | awk '{print $2}'; }
median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "nan"; else print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }
printf '%-4s %-10s %12s %12s\n' run journal round_med_us round_p99_us
: >"$out/with"; : >"$out/without"
for i in $(seq 1 "$pairs"); do
  for mode in with without; do
    flag=""; [[ $mode == without ]] && flag="--no-journal"
    "$mitl" launch "$scenario" --out "$out/$mode$i" --domain "$domain" --lookahead off $flag >/dev/null
    med=$(field round_us_median "$out/$mode$i/trace.json"); p99=$(field round_us_p99 "$out/$mode$i/trace.json")
    printf '%-4s %-10s %12.1f %12.1f\n' "$i" "$mode" "$med" "$p99"
    echo "$med" >>"$out/$mode"
  done
done
w=$(median <"$out/with"); wo=$(median <"$out/without")
printf 'median round: with the journal %.1f us, without %.1f us, ratio %.3f\n' "$w" "$wo" "$(awk -v a="$w" -v b="$wo" 'BEGIN {print a / b}')"
