#!/usr/bin/env bash
# Installs what is missing, builds what the demo runs, and runs the paper's case study: check,
# decompose, the whole method as six OS processes over DDS (mitl launch), pictures and the
# replay page. Prints the verdict and where the trace, the pictures and the page are.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
mitl_install_deps
echo "== build ($MITL_BUILD): mitl and the processes of a launch (not the tests: deploy/test.sh builds those)"
# cmake --build prints ninja's progress, one line per step.
MITL_TARGETS="mitl mitl-world mitl-heavy mitl-agile" mitl_build "$MITL_BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo
MITL="$MITL_BUILD/tools/mitl"
SCENARIO="$MITL_ROOT/deploy/scenarios/paper_case_study.yaml"
OUT="${1:-$MITL_ROOT/out/paper_case_study}"
mkdir -p "$OUT"

echo "== mitl check"
"$MITL" check "$SCENARIO"
echo "== mitl decompose (Table I of the paper)"
"$MITL" decompose "$SCENARIO"
echo "== mitl launch: the world and one OS process per robot over Fast DDS"
set +e
"$MITL" launch "$SCENARIO" --out "$OUT" --domain "${MITL_DOMAIN:-42}"
verdict=$?
set -e
echo "== mitl render"
"$MITL" render "$OUT/trace.json" --out "$OUT/pictures"
echo "== mitl replay"
"$MITL" replay "$OUT/trace.json" --out "$OUT/replay.html"
echo
echo "trace:    $OUT/trace.json"
echo "pictures: $OUT/pictures/"
echo "replay:   $OUT/replay.html (open it in a browser)"
exit $verdict
