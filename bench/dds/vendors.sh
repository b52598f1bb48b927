#!/usr/bin/env bash
# Fast DDS, Cyclone DDS and mixed, measured in one run so that they can be compared. RUNS
# rounds; in each, for every setup (the order rotates from round to round, so that machine
# load hits all alike):
#   - `mitl launch` of the case study with --transport fastdds|cyclone|mixed, each launch on a
#     domain of its own: wall time including discovery (what a user waits for), discovery, run
#     wall and round median and p99 over the rounds held (trace.json's "run");
#   - the raw two-process ping-pong of the setup's pairing (bench/dds_pingpong, same QoS as the
#     run's streams, 64 B median): Fast DDS <-> Fast DDS, Cyclone <-> Cyclone, and for mixed
#     Fast DDS ping <-> Cyclone pong (the world is on Fast DDS, half its robots on Cyclone) and
#     the reverse, Cyclone ping <-> Fast DDS pong.
# Prints every run (pingpong_us: the setup's pairing; reverse_pp_us: Cyclone ping <-> Fast DDS
# pong, mixed only), then a Markdown table of the medians per setup: round, launch wall,
# ping-pong, round / ping-pong, and each setup against fastdds.
#
#   bench/dds/vendors.sh [BUILD_DIR] [RUNS]     (default: build, 5)
# Environment: MITL_BENCH_DOMAIN first domain (default 150; up to 70 consecutive ones are
# used, wrapping), MITL_BENCH_PINGPONG_COUNT round trips per ping-pong (default 1000).
# Exits 1, with the failed command's log, when a launch or a ping-pong fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
runs="${2:-5}"
mitl="$build/tools/mitl"
pingpong="$build/bench/dds/dds_pingpong"
scenario="$root/deploy/scenarios/paper_case_study.yaml"
count="${MITL_BENCH_PINGPONG_COUNT:-1000}"
base="${MITL_BENCH_DOMAIN:-150}"
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "vendors: RUNS must be a positive number, not '$runs'" >&2; exit 2; }
[[ "$base" =~ ^[0-9]+$ ]] && ((base <= 232)) || { echo "vendors: MITL_BENCH_DOMAIN must be in 0..232" >&2; exit 2; }
for exe in "$mitl" "$pingpong"; do
  [[ -x "$exe" ]] || { echo "vendors: $exe not built (cmake --build $build)" >&2; exit 2; }
done

out="$(mktemp -d)"
current=""  # process group (timeout's) of the command running now
failed=0
cleanup() {
  if [[ -n "$current" ]] && kill -0 "$current" 2>/dev/null; then
    kill -TERM -- "-$current" 2>/dev/null || true
    sleep 1
    kill -KILL -- "-$current" 2>/dev/null || true
    wait "$current" 2>/dev/null || true
  fi
  if ((failed)); then echo "vendors: logs kept in $out" >&2; else rm -rf "$out"; fi
}
trap cleanup EXIT
trap 'failed=1; echo "vendors: interrupted" >&2; exit 130' INT TERM

fail() {
  failed=1
  echo "vendors: $1" >&2
  [[ -n "${2:-}" && -f "$2" ]] && tail -n 30 "$2" >&2
  exit 1
}

# run LOG LIMIT_S CMD...: CMD under timeout, which puts it (and its children) in a process
# group of its own that cleanup can end; output to LOG.
run() {
  local log=$1 limit=$2 rc=0
  shift 2
  timeout -k 5 "$limit" "$@" >"$log" 2>&1 &
  current=$!
  wait "$current" || rc=$?
  current=""
  return "$rc"
}

span=$((233 - base < 70 ? 233 - base : 70))
k=0
next_domain() { domain=$((base + k % span)); k=$((k + 1)); }

field() { grep -o "\"$1\": [0-9.e+-]*" "$2" | tail -1 | awk '{print $2}'; }
median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print "nan"; else print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }
# Vendors of the run's processes (trace.json "run"."vendors"), e.g. "cyclone fastdds".
vendors_of() { awk '/"vendors": \{/ {f = 1; next} f && /\}/ {exit} f {gsub(/[",]/, "", $2); print $2}' "$1" | sort -u | xargs; }

# launch SETUP RUN: one `mitl launch`; appends "wall discovery run_wall round_med round_p99".
launch() {
  local setup=$1 i=$2 dir="$out/$1-$2" start wall trace med p99 disc runwall got want
  next_domain
  start=$(date +%s.%N)
  run "$dir.log" 300 "$mitl" launch "$scenario" --out "$dir" --domain "$domain" --transport "$setup" ||
    fail "launch --transport $setup (run $i, domain $domain) failed with status $?" "$dir.log"
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')
  trace="$dir/trace.json"
  [[ -f "$trace" ]] || fail "launch --transport $setup (run $i): no $trace" "$dir.log"
  grep -q '"dropped": \[\]' "$trace" || fail "launch --transport $setup (run $i): robots were dropped" "$dir.log"
  got=$(vendors_of "$trace")
  case $setup in mixed) want="cyclone fastdds" ;; *) want=$setup ;; esac
  [[ "$got" == "$want" ]] || fail "launch --transport $setup (run $i): processes ran on '$got', expected '$want'" "$dir.log"
  med=$(field round_us_median "$trace")
  p99=$(field round_us_p99 "$trace")
  disc=$(field discovery_s "$trace")
  runwall=$(field wall_s "$trace")
  [[ -n "$med" && -n "$p99" && -n "$disc" && -n "$runwall" ]] || fail "launch --transport $setup (run $i): $trace lacks run fields"
  echo "$wall $disc $runwall $med $p99" >>"$out/$setup.rows"
  printf '%-4s %-8s %6s %8.3f %8.3f %8.3f %12.1f %12.1f' "$i" "$setup" "$domain" "$wall" "$disc" "$runwall" "$med" "$p99"
}

# pingpong PING PONG RUN: one ping-pong; appends the 64 B median to pp-PING-PONG.rows, prints it.
pingpong() {
  local ping=$1 pong=$2 i=$3 log="$out/pp-$1-$2-$3.log" pp
  next_domain
  run "$log" 180 "$pingpong" --count "$count" --domain "$domain" --ping-vendor "$ping" --pong-vendor "$pong" ||
    fail "ping-pong $ping <-> $pong (run $i, domain $domain) failed with status $?" "$log"
  pp=$(awk '$2 == "B" && $1 == 64 {print $3}' "$log")
  [[ -n "$pp" ]] || fail "ping-pong $ping <-> $pong (run $i): no 64 B result" "$log"
  echo "$pp" >>"$out/pp-$ping-$pong.rows"
  printf ' %11.1f' "$pp"
}

setups=(fastdds cyclone mixed)
echo "vendors: $runs rounds of ${setups[*]}; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-4s %-8s %6s %8s %8s %8s %12s %12s %11s %11s\n' run setup domain wall_s disc_s run_s round_med_us round_p99_us pingpong_us reverse_pp_us
for i in $(seq 1 "$runs"); do
  for j in 0 1 2; do
    setup=${setups[$(((i - 1 + j) % 3))]}
    launch "$setup" "$i"
    case $setup in
      fastdds) pingpong fastdds fastdds "$i" ;;
      cyclone) pingpong cyclone cyclone "$i" ;;
      mixed) pingpong fastdds cyclone "$i"; pingpong cyclone fastdds "$i" ;;
    esac
    echo
  done
done

col() { awk -v c="$2" '{print $c}' "$out/$1.rows" | median; }
ppmed() { median <"$out/pp-$1-$2.rows"; }
declare -A round wall pp
for s in "${setups[@]}"; do
  round[$s]=$(col "$s" 4)
  wall[$s]=$(col "$s" 1)
done
pp[fastdds]=$(ppmed fastdds fastdds)
pp[cyclone]=$(ppmed cyclone cyclone)
pp[mixed]=$(ppmed fastdds cyclone)
reverse=$(ppmed cyclone fastdds)
ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }

echo
echo "Medians of $runs runs ($(nproc) cores, load at the end $(cut -d' ' -f1-3 /proc/loadavg)):"
echo
echo "| setup | round median (µs) | launch wall (s) | ping-pong RTT (µs) | round / ping-pong | round vs fastdds | ping-pong vs fastdds | wall vs fastdds |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for s in "${setups[@]}"; do
  name=$s
  [[ $s == mixed ]] && name="mixed (ping-pong: Fast DDS ping, Cyclone pong)"
  printf '| %s | %.0f | %.2f | %.0f | %s | %s | %s | %s |\n' "$name" "${round[$s]}" "${wall[$s]}" "${pp[$s]}" \
    "$(ratio "${round[$s]}" "${pp[$s]}")" "$(ratio "${round[$s]}" "${round[fastdds]}")" \
    "$(ratio "${pp[$s]}" "${pp[fastdds]}")" "$(ratio "${wall[$s]}" "${wall[fastdds]}")"
done
printf '| mixed, reverse ping-pong (Cyclone ping, Fast DDS pong) | | | %.0f | %s | | %s | |\n' "$reverse" \
  "$(ratio "${round[mixed]}" "$reverse")" "$(ratio "$reverse" "${pp[fastdds]}")"
