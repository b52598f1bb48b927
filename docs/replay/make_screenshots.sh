#!/usr/bin/env bash
# Screenshots of `mitl replay` on the paper's case study for docs/replay.md: simulates
# deploy/scenarios/paper_case_study.yaml, writes the page and has headless Chromium save it at
# three ticks into docs/replay/: early (R0 collecting from R2 over a link), mid-exchange (R0
# delivering to R1 in round 2) and the end of the run (every term decided). Then the online
# case study (deploy/scenarios/case_study_online.yaml) with its task panel, taller: R0
# carrying the first task's request (replay_tasks).
#   docs/replay/make_screenshots.sh            # mitl from $MITL_BUILD (default build/)
#   MITL=/path/to/mitl docs/replay/make_screenshots.sh
# Needs chromium and python3 (deploy/common.sh installs both).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
mitl="${MITL:-${MITL_BUILD:-$root/build}/tools/mitl}"
[ -x "$mitl" ] || { echo "no mitl at $mitl (build it, or set MITL=...)" >&2; exit 2; }
command -v chromium >/dev/null || { echo "chromium is not installed" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/mitl-replay-shots.XXXXXX")"
trap 'rm -rf "$work"' EXIT
"$mitl" sim "$root/deploy/scenarios/paper_case_study.yaml" --out "$work/sim" >/dev/null
"$mitl" replay "$work/sim/trace.json" --out "$work/page.html" >/dev/null

# The ticks, from the trace: the second bundle collected, the second delivered, the last tick.
read -r early mid end < <(python3 - "$work/sim/trace.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
def nth_first(kind, n):
    seen = []
    for e in t["events"]:
        key = (e.get("from"), e.get("seq"))
        if e["type"] == kind and key not in seen:
            seen.append(key)
            if len(seen) == n:
                return e["tick"]
    return 0
ticks = next(iter(t["robots"].values()))["path"]["ticks"]
print(nth_first("collect", 2), nth_first("deliver", 2), ticks - 1)
PY
)

"$mitl" sim "$root/deploy/scenarios/case_study_online.yaml" --out "$work/online" >/dev/null
"$mitl" replay "$work/online/trace.json" --out "$work/online.html" >/dev/null
# Halfway between the first request's collection and its delivery.
carried=$(python3 -c 'import json, sys; q = next(q for t in json.load(open(sys.argv[1]))["tasks"] for q in t["requests"]); print((q["collected"] + q["delivered"]) // 2)' "$work/online/trace.json")

shot() {  # shot NAME TICK [PAGE [WIDTH,HEIGHT]]
  local profile="$work/profile-$1"
  # HOME in the work directory too: Chromium's crash handler keeps its database under it.
  HOME="$work/home" DBUS_SESSION_BUS_ADDRESS=disabled: timeout 120 chromium --headless --no-sandbox --disable-gpu \
    --no-first-run --disable-dev-shm-usage --hide-scrollbars --user-data-dir="$profile" \
    --window-size="${4:-1400,1000}" --virtual-time-budget=1000 --screenshot="$here/$1.png" \
    "file://${3:-$work/page.html}#t=$2" >/dev/null 2>&1
  echo "$here/$1.png (tick $2)"
}
mkdir -p "$work/home"
shot replay_early "$early"
shot replay_exchange "$mid"
shot replay_end "$end"
shot replay_tasks "$carried" "$work/online.html" 1400,1700
echo "page: $(wc -c <"$work/page.html") bytes for a trace of $(wc -c <"$work/sim/trace.json") bytes"
