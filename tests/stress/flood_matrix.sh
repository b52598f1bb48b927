#!/usr/bin/env bash
# Issue 20's flood acceptance, not in CI (minutes of full-speed traffic): the paper's case study
# under `mitl launch --lookahead off` over fastdds, cyclone and mixed, while mitl-rogue floods one
# topic with valid-looking samples written as fast as its writer takes them, RUNS times per
# (transport, flood). Each run must end with exit 0, no robot dropped and the trace equal to
# `mitl sim`'s; the table gives median wall time of the launch against an unflooded run and the
# world's peak RSS.
#   tests/stress/flood_matrix.sh [BUILD_DIR] [RUNS] [FLOOD_VENDOR] [TRANSPORTS] [FLOODS]
#   (defaults: build 5 cyclone "fastdds cyclone mixed" all; FLOODS: topics to keep, e.g. "none obs/R2")
set -u
BUILD=${1:-build}
RUNS=${2:-5}
VENDOR=${3:-cyclone}
TRANSPORTS=${4:-fastdds cyclone mixed}
ONLY=${5:-}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
MITL=$ROOT/$BUILD/tools/mitl
ROGUE=$ROOT/$BUILD/tests/programs/mitl-rogue
S=$ROOT/deploy/scenarios/paper_case_study.yaml
WORK=$(mktemp -d /tmp/mitl-flood.XXXXXX)
trap 'pkill -TERM -f "mitl-rogue --scenario $S --domain 7[0-9]" 2>/dev/null; rm -rf "$WORK"' EXIT
DOMAIN=71
"$MITL" sim "$S" --lookahead off --out "$WORK/sim" >/dev/null 2>&1 || { echo "mitl sim failed"; exit 1; }

same_trace() {  # same_trace A B: equal apart from "run"
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for t in (a, b): t.pop("run", None)
sys.exit(0 if a == b else 1)
PY
}

median() { sort -n | awk '{v[NR]=$1} END {if (NR==0) print "-"; else print v[int((NR+1)/2)]}'; }

floods=("none 0 0" "dec/R1 5000 65536" "dec/R1 20000 4096" "obs/R2 5000 65536" "obs/R2 20000 4096"
        "status/R1 20000 0" "control 20000 0")
# held: runs in which the world waited past the deadline for a flooded robot (design.md, "Hostile domain")
printf "%-9s %-20s %5s %5s %5s %9s %9s %s\n" transport flood runs ok held wall_s rss_MB failures
failed=0
for transport in $TRANSPORTS; do
  for f in "${floods[@]}"; do
    set -- $f
    topic=$1 count=$2 bytes=$3
    if [ -n "$ONLY" ] && [[ " $ONLY " != *" $topic "* ]]; then continue; fi
    ok=0; held=0; walls=(); rsss=(); why=""
    for ((i = 0; i < RUNS; i++)); do
      out=$WORK/run; rm -rf "$out"
      if [ "$topic" != none ]; then
        "$ROGUE" --scenario "$S" --domain $DOMAIN --flood "$topic" --flood-count "$count" \
          --flood-bytes $((bytes > 0 ? bytes : 1)) --flood-vendor "$VENDOR" --flood-wait-ms 20000 \
          >"$WORK/rogue.out" 2>&1 &
        rogue=$!
        sleep 1
      fi
      start=$(date +%s.%N)
      "$MITL" launch "$S" --out "$out" --domain $DOMAIN --lookahead off --transport "$transport" >"$WORK/launch.out" 2>&1
      rc=$?
      end=$(date +%s.%N)
      [ "$topic" != none ] && wait $rogue
      grep -q "waiting longer" "$out/logs/world.log" 2>/dev/null && held=$((held + 1))
      rss=$(sed -n 's/.*world \([0-9.]*\).*/\1/p' "$WORK/launch.out" | tail -1)
      if [ $rc -eq 0 ] && ! grep -q "dropped" "$out/logs/world.log" 2>/dev/null && same_trace "$WORK/sim/trace.json" "$out/trace.json"; then
        ok=$((ok + 1))
      else
        why="$why run$i:rc=$rc"
        grep -q "dropped" "$out/logs/world.log" 2>/dev/null && why="$why,dropped"
        cp -r "$out" "/tmp/mitl-flood-failed-$transport-${topic//\//_}-$i" 2>/dev/null
      fi
      walls+=("$(echo "$end - $start" | bc)"); rsss+=("${rss:-0}")
      DOMAIN=$((DOMAIN == 79 ? 71 : DOMAIN + 1))
    done
    [ $ok -ne "$RUNS" ] && failed=1
    printf "%-9s %-20s %5d %5d %5d %9s %9s %s\n" "$transport" "$topic ${count}x${bytes}" "$RUNS" "$ok" "$held" \
      "$(printf '%s\n' "${walls[@]}" | median)" "$(printf '%s\n' "${rsss[@]}" | median)" "$why"
  done
done
exit $failed
