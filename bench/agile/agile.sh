#!/usr/bin/env bash
# Several agile robots (docs/design.md §3a): how much sooner the request exchange ends with K
# agile robots than with one. For each number of heavy robots, `mitl generate` writes the scale
# family (core/include/mitl/model/scenario_generator.hpp: 8x8 regions in snake order, windows
# after t_total) with K agile robots (R0, A1, ..., each starting on its chain), and `mitl sim`
# runs it in one process. Configurations per heavy count: K = 1 with exchange paper and direct,
# then every other K of --agile with strategy partition and staggered (exchange paper); a K
# above the heavy count is skipped. Prints a Markdown table per configuration:
#   heavy, agile, strategy, exchange
#   exchange end    the run summary's "exchange finished at" (exchange_end_tick(): the last
#                   exchange event of the trace), in ticks and time units
#   t_worst         the worst-case bound of the agile robots as implemented (ScenarioSweep::t_worst)
#   t_total         Lemma IV-5 generalised to the strategy (ScenarioSweep::t_total)
#   within bound?   exchange end <= t_worst
#   all hold        every mission satisfied
#   sim wall        wall time of the whole `mitl sim` process, in seconds
# and then, per heavy count, the speed-up of each configuration: the exchange end of K = 1 with
# exchange paper divided by its own.
#
#   bench/agile/agile.sh [--build DIR] [--heavy "16 64 256"] [--agile "1 2 4 8"] [--seed S]
#                        [--obstacles D] [--keep DIR]
# Defaults: --build build, --heavy "16 64 256", --agile "1 2 4 8", seed 1, obstacles 0, a
# temporary directory removed at the end.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build"
heavy_list="16 64 256"
agile_list="1 2 4 8"
seed=1
obstacles=0
keep=""
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --heavy) heavy_list="$2"; shift 2 ;;
    --agile) agile_list="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --obstacles) obstacles="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "agile.sh: unknown option $1" >&2; usage ;;
  esac
done
for x in $heavy_list $agile_list; do
  [[ "$x" =~ ^[0-9]+$ ]] || { echo "agile.sh: --heavy and --agile take numbers, got $x" >&2; exit 2; }
done
mitl="$build/tools/mitl"
[[ -x "$mitl" ]] || { echo "agile.sh: $mitl not built (cmake --build $build --target mitl)" >&2; exit 2; }
if [[ -n "$keep" ]]; then
  out="$keep"
  mkdir -p "$out"
else
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi

# "t=12.5 (tick 250)" after a label in the run summary: prints "250 12.5".
tick_after() { grep -o "$1 t=[0-9.e+-]* (tick [0-9]*)" "$2" | head -1 | sed 's/.*t=\([0-9.e+-]*\) (tick \([0-9]*\))/\2 \1/'; }

results="$out/results.tsv"
: >"$results"
echo "| heavy | agile | strategy | exchange | exchange end (ticks) | exchange end (time) | t_worst (ticks) | t_total (ticks) | within bound? | all hold | sim wall (s) |"
echo "|---:|---:|---|---|---:|---:|---:|---:|---|---|---:|"
for n in $heavy_list; do
  configs=("1 - paper" "1 - direct")
  for k in $agile_list; do
    (( k == 1 )) && continue
    (( k <= n )) || { echo "agile.sh: $k agile robots for $n heavy robots skipped (more agile than heavy)" >&2; continue; }
    configs+=("$k partition paper" "$k staggered paper")
  done
  for cfg in "${configs[@]}"; do
    read -r k strategy exchange <<<"$cfg"
    dir="$out/h$n-a$k-$strategy-$exchange"
    mkdir -p "$dir"
    gen=(--robots "$n" --agile "$k" --exchange "$exchange" --obstacles "$obstacles" --seed "$seed")
    [[ "$strategy" != "-" ]] && gen+=(--strategy "$strategy")
    "$mitl" generate "${gen[@]}" --out "$dir/scenario.yaml" 2>"$dir/generate.log" ||
      { echo "agile.sh: generate failed for $cfg, $n heavy:" >&2; cat "$dir/generate.log" >&2; exit 1; }
    rc=0
    t0=$EPOCHREALTIME
    "$mitl" sim "$dir/scenario.yaml" --out "$dir" >"$dir/sim.log" 2>&1 || rc=$?
    t1=$EPOCHREALTIME
    # `mitl sim` exits 1 when a mission is violated: still a measurement, but say so.
    if (( rc != 0 && rc != 1 )); then
      echo "agile.sh: mitl sim failed for $cfg, $n heavy (exit $rc):" >&2
      tail -20 "$dir/sim.log" >&2
      exit 1
    fi
    read -r end_tick end_time < <(tick_after "exchange finished at" "$dir/sim.log" || true) || true
    read -r worst _ < <(tick_after "worst-case bound" "$dir/sim.log" || true) || true
    read -r total _ < <(tick_after "t_total (Lemma IV-5) =" "$dir/sim.log" || true) || true
    wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.2f", b - a}')
    within="-"
    [[ -n "${end_tick:-}" && -n "${worst:-}" ]] && { (( end_tick <= worst )) && within=yes || within=NO; }
    hold=$([[ $rc == 0 ]] && echo yes || echo NO)
    echo "| $n | $k | $strategy | $exchange | ${end_tick:--} | ${end_time:--} | ${worst:--} | ${total:--} | $within | $hold | $wall |"
    printf '%s\t%s\t%s\t%s\t%s\n' "$n" "$k" "$strategy" "$exchange" "${end_tick:-}" >>"$results"
    [[ -z "$keep" ]] && rm -f "$dir/trace.json"
    unset end_tick end_time worst total
  done
done

echo
echo "Speed-up of the exchange end against one agile robot with exchange paper (same heavy count):"
echo
echo "| heavy | agile | strategy | exchange | exchange end (ticks) | speed-up vs K=1 paper |"
echo "|---:|---:|---|---|---:|---:|"
awk -F'\t' '
  $2 == 1 && $4 == "paper" { base[$1] = $5 }
  { rows[NR] = $0 }
  END {
    for (i = 1; i <= NR; ++i) {
      split(rows[i], f, "\t")
      b = base[f[1]]
      s = (b != "" && f[5] != "" && f[5] > 0) ? sprintf("%.2fx", b / f[5]) : "-"
      printf "| %s | %s | %s | %s | %s | %s |\n", f[1], f[2], f[3], f[4], (f[5] == "" ? "-" : f[5]), s
    }
  }' "$results"
