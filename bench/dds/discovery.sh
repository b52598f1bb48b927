#!/usr/bin/env bash
# Discovery time against the number of processes, for every discovery mode of both vendors:
#   fastdds/simple   Fast DDS, multicast SPDP (the default)
#   fastdds/server   Fast DDS Discovery Server, the world's participant serving (--discovery server)
#   cyclone/simple   Cyclone DDS, multicast SPDP
#   cyclone/peers    Cyclone DDS, static unicast peers, no multicast (--discovery peers)
# For each process count P (the world and P-1 heavy robots with trivial missions on a grid of
# 5x5 regions, bench/dds/grid_scenario.py; the run itself is 21 ticks), RUNS rounds of one
# `mitl launch` per setup, the order rotating from round to round so that machine load hits
# all alike, each launch on a domain of its own. Measured: discovery_s from trace.json's "run"
# (from the world's participant being created to every agent pinned: the agents' own start-up
# included, since they start with the world) and the launch's wall time. Then, per vendor, the
# start-up floor: the wall time of P-1 agents alone (no world; server / peers discovery, so they
# announce themselves to nobody) that start, create their participant and endpoints, wait
# 0.1 s for a world and exit, i.e. what no discovery mode can save. Prints every launch, then
# a Markdown table of the medians per process count with server / simple and peers / simple.
#
#   bench/dds/discovery.sh [BUILD_DIR] [RUNS] [PROCESS_COUNTS...]   (default: build, 3, 5 10 20 30 50)
# Environment: MITL_BENCH_DOMAIN first domain (default 180; up to 20 consecutive ones are used,
# wrapping), MITL_BENCH_SETUPS the setups to run (default: all four above).
# A launch that fails or drops a robot (simple discovery of 50 processes does, now and then, on
# a loaded 2-core machine) is reported with the tail of its log, counted in the table and left
# out of the medians; its logs are kept. Exits 1 when any launch failed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
runs="${2:-3}"
shift $(($# < 2 ? $# : 2))
counts=("$@")
((${#counts[@]})) || counts=(5 10 20 30 50)
mitl="$build/tools/mitl"
base="${MITL_BENCH_DOMAIN:-180}"
read -r -a setups <<<"${MITL_BENCH_SETUPS:-fastdds/simple fastdds/server cyclone/simple cyclone/peers}"
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "discovery: RUNS must be a positive number, not '$runs'" >&2; exit 2; }
[[ "$base" =~ ^[0-9]+$ ]] && ((base <= 232)) || { echo "discovery: MITL_BENCH_DOMAIN must be in 0..232" >&2; exit 2; }
for p in "${counts[@]}"; do
  [[ "$p" =~ ^[0-9]+$ ]] && ((p >= 2 && p <= 200)) || { echo "discovery: process counts are 2..200, not '$p'" >&2; exit 2; }
done
for s in "${setups[@]}"; do
  case $s in fastdds/simple | fastdds/server | cyclone/simple | cyclone/peers) ;;
    *) echo "discovery: unknown setup '$s' (fastdds/simple fastdds/server cyclone/simple cyclone/peers)" >&2; exit 2 ;;
  esac
done
for exe in "$mitl" "$build/agents/mitl-heavy"; do
  [[ -x "$exe" ]] || { echo "discovery: $exe not built (cmake --build $build)" >&2; exit 2; }
done
command -v python3 >/dev/null || { echo "discovery: needs python3 (grid_scenario.py)" >&2; exit 2; }

out="$(mktemp -d)"
current=""  # process group (timeout's) of the launch running now
failed=0
cleanup() {
  if [[ -n "$current" ]] && kill -0 "$current" 2>/dev/null; then
    kill -TERM -- "-$current" 2>/dev/null || true
    sleep 1
    kill -KILL -- "-$current" 2>/dev/null || true
    wait "$current" 2>/dev/null || true
  fi
  if ((failed)); then echo "discovery: logs kept in $out" >&2; else rm -rf "$out"; fi
}
trap cleanup EXIT
trap 'failed=1; echo "discovery: interrupted" >&2; exit 130' INT TERM

fail() {
  failed=1
  echo "discovery: $1" >&2
  [[ -n "${2:-}" && -f "$2" ]] && tail -n 30 "$2" >&2
  exit 1
}

span=$((233 - base < 20 ? 233 - base : 20))
k=0
next_domain() { domain=$((base + k % span)); k=$((k + 1)); }
field() { grep -o "\"$1\": [0-9.e+-]*" "$2" | tail -1 | awk '{print $2}'; }
median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "nan"; else print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }

# failed PROCESSES SETUP RUN WHY LOG: reports a failed launch, counts it, keeps its logs.
failed_launch() {
  failed=1
  echo "$4" >>"$out/$1-${2/\//-}.failed"
  printf '%-9s %-15s %-4s %6s %s\n' "$1" "$2" "$3" "$domain" "FAILED: $4 (logs: $5)"
  tail -n 5 "$5" | sed 's/^/    /'
}

# launch PROCESSES SETUP RUN: one launch; appends "discovery wall" to PROCESSES-SETUP.rows.
launch() {
  local p=$1 setup=$2 i=$3 vendor=${2%/*} mode=${2#*/} name dir start wall disc rc=0
  name="$p-${setup/\//-}-$i"
  dir="$out/$name"
  next_domain
  start=$(date +%s.%N)
  # --deadline-ms: a loaded 2-core machine with 50 processes may take longer than the default 2 s
  # for one round; a drop would end the measurement (and is reported below), not skew it.
  timeout -k 5 600 "$mitl" launch "$out/grid-$p.yaml" --out "$dir" --domain "$domain" --transport "$vendor" \
    --discovery "$mode" --deadline-ms 10000 >"$dir.log" 2>&1 &
  current=$!
  wait "$current" || rc=$?
  current=""
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
  if ((rc != 0)); then failed_launch "$p" "$setup" "$i" "exit $rc" "$dir.log"; return; fi
  if [[ ! -f "$dir/trace.json" ]]; then failed_launch "$p" "$setup" "$i" "no trace.json" "$dir.log"; return; fi
  if ! grep -q '"dropped": \[\]' "$dir/trace.json"; then failed_launch "$p" "$setup" "$i" "robots dropped" "$dir.log"; return; fi
  disc=$(field discovery_s "$dir/trace.json")
  [[ -n "$disc" ]] || fail "launch of $p processes, $setup (run $i): no discovery_s in the trace" "$dir.log"
  echo "$disc $wall" >>"$out/$p-${setup/\//-}.rows"
  printf '%-9s %-15s %-4s %6s %11.3f %9.3f %s\n' "$p" "$setup" "$i" "$domain" "$disc" "$wall" "$(cut -d' ' -f1 /proc/loadavg)"
  rm -rf "$dir" "$dir.log"
}

# floor PROCESSES VENDOR RUN: PROCESSES-1 agents without a world; appends the wall time to
# PROCESSES-VENDOR-floor.rows.
floor() {
  local p=$1 vendor=$2 i=$3 mode start wall pids=()
  mode=$([[ $vendor == fastdds ]] && echo server || echo peers)
  next_domain
  start=$(date +%s.%N)
  for r in $(seq 1 $((p - 1))); do
    # --insecure: no secret needed, as no world will come; they exit 5 after 0.1 s.
    "$build/agents/mitl-heavy" --scenario "$out/grid-$p.yaml" --robot "R$r" --domain "$domain" --transport "$vendor" \
      --discovery "$mode" --startup-timeout-ms 100 --insecure >/dev/null 2>&1 &
    pids+=($!)
  done
  wait "${pids[@]}" || true
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
  echo "$wall" >>"$out/$p-$vendor-floor.rows"
  printf '%-9s %-15s %-4s %6s %11s %9.3f %s\n' "$p" "$vendor/floor" "$i" "$domain" "" "$wall" "$(cut -d' ' -f1 /proc/loadavg)"
}

echo "discovery: ${counts[*]} processes x ${setups[*]}, $runs runs each; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-9s %-15s %-4s %6s %11s %9s %s\n' processes setup run domain discovery_s wall_s load1
for p in "${counts[@]}"; do
  python3 "$root/bench/dds/grid_scenario.py" $((p - 1)) >"$out/grid-$p.yaml"
  for i in $(seq 1 "$runs"); do
    for j in $(seq 0 $((${#setups[@]} - 1))); do
      launch "$p" "${setups[$(((i - 1 + j) % ${#setups[@]}))]}" "$i"
    done
    for vendor in fastdds cyclone; do
      [[ " ${setups[*]} " == *" $vendor/"* ]] && floor "$p" "$vendor" "$i"
    done
  done
done

col() { if [[ -f "$out/$1.rows" ]]; then awk -v c="$2" '{print $c}' "$out/$1.rows" | median; else echo nan; fi; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {if (a == "nan" || b == "nan" || b == 0) print "–"; else printf "%.2f", a / b}'; }
cell() { awk -v a="$1" 'BEGIN {if (a == "nan") print "–"; else printf "%.2f", a}'; }
# " (N failed)" when launches of $1 failed.
fails() { [[ -f "$out/$1.failed" ]] && printf ' (%s failed)' "$(wc -l <"$out/$1.failed")"; true; }

echo
echo "Medians of $runs runs ($(nproc) cores, load at the end $(cut -d' ' -f1-3 /proc/loadavg)); discovery s (launch wall s):"
echo
echo "| processes | Fast DDS simple | Fast DDS server | server / simple | Fast DDS start-up floor | Cyclone simple | Cyclone peers | peers / simple | Cyclone start-up floor |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for p in "${counts[@]}"; do
  fs=$(col "$p-fastdds-simple" 1) fv=$(col "$p-fastdds-server" 1) cs=$(col "$p-cyclone-simple" 1) cp=$(col "$p-cyclone-peers" 1)
  fsw=$(col "$p-fastdds-simple" 2) fvw=$(col "$p-fastdds-server" 2) csw=$(col "$p-cyclone-simple" 2) cpw=$(col "$p-cyclone-peers" 2)
  printf '| %s | %s (%s)%s | %s (%s)%s | %s | %s | %s (%s)%s | %s (%s)%s | %s | %s |\n' "$p" \
    "$(cell "$fs")" "$(cell "$fsw")" "$(fails "$p-fastdds-simple")" "$(cell "$fv")" "$(cell "$fvw")" \
    "$(fails "$p-fastdds-server")" "$(ratio "$fv" "$fs")" "$(cell "$(col "$p-fastdds-floor" 1)")" \
    "$(cell "$cs")" "$(cell "$csw")" "$(fails "$p-cyclone-simple")" "$(cell "$cp")" "$(cell "$cpw")" \
    "$(fails "$p-cyclone-peers")" "$(ratio "$cp" "$cs")" "$(cell "$(col "$p-cyclone-floor" 1)")"
done
((failed == 0)) || { echo; echo "discovery: some launches failed; their logs are in $out" >&2; exit 1; }
