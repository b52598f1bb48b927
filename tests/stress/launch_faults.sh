#!/usr/bin/env bash
# The stress of issue 19: every kill, stall and restart launch test, PASSES times in a row under
# `ctest -j2`, with a CPU hog beside them (one busy loop per core, unless --no-hog). Before the
# stall cascade was fixed (Fast DDS's shared-memory port lock, docs/design.md §3a and
# docs/limits.md) this failed about one pass in 60; prints each pass and the totals, exits 1 if
# any pass failed. Not part of CI (it takes about 2 minutes per pass on 2 cores).
#
#   tests/stress/launch_faults.sh [BUILD_DIR] [PASSES] [--no-hog]     (default: build, 50)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
passes="${2:-50}"
hog=1
[[ "${3:-}" == "--no-hog" ]] && hog=0
tests='ExperimentLaunch.KillAndStall|Launch.Killed|Launch.Stalled|Restart|Launch.ARestart|LaunchOver.Killed|LaunchOver.Stalled'
logs="$(mktemp -d)"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
if [[ $hog == 1 ]]; then
  for _ in $(seq 1 "$(nproc)"); do (while :; do :; done) & pids+=($!); done
fi
ok=0; failed=0
for i in $(seq 1 "$passes"); do
  if ctest --test-dir "$build" -R "$tests" -E '^Restart\.' -j 2 --timeout 600 >"$logs/pass$i.log" 2>&1; then
    ok=$((ok + 1))
  else
    failed=$((failed + 1))
    grep -E '\*\*\*|Failed' "$logs/pass$i.log" | head -5 || true
  fi
  echo "pass $i: $(grep -o '[0-9]* tests failed out of [0-9]*' "$logs/pass$i.log" || echo 'no result')"
done
echo "passes: $ok ok, $failed failed (logs in $logs)"
[[ $failed == 0 ]]
