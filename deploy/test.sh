#!/usr/bin/env bash
# Installs what is missing, builds, runs every test (ctest), the unit tests again under
# ASan + UBSan, and the fuzz targets briefly. The exit code is the truth.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
mitl_install_deps

echo "== build ($MITL_BUILD)"
mitl_build "$MITL_BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMITL_WERROR=ON
echo "== node packages for the journal check (tests/node: @mcap/core, the reference MCAP reader)"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  # The machines come with Node; a bare Debian one gets it from Debian.
  sudo=""; if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null || true
fi
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "deploy/test.sh: node and npm are required: tests/integration/journal_node_test.cpp reads the run journal" \
       "with @mcap/core (tests/node/check_journal.mjs); install them (apt-get install nodejs npm)" >&2
  exit 1
fi
npm ci --no-audit --no-fund --loglevel=error --prefix "$MITL_ROOT/tests/node" >/dev/null
echo "== ctest"
export MITL_REQUIRE_NODE=1  # tests/integration/journal_node_test.cpp: fail, not skip, without node
export MITL_REQUIRE_CHROMIUM=1  # tests/integration/replay_test.cpp: fail, not skip, without a browser
ctest --test-dir "$MITL_BUILD" --output-on-failure -j "$MITL_JOBS" --timeout 600

echo "== unit tests under AddressSanitizer + UndefinedBehaviorSanitizer"
mitl_build "$MITL_ROOT/build-asan" -DCMAKE_BUILD_TYPE=Debug -DMITL_SANITIZE=ON -DMITL_WITH_DDS=OFF -DMITL_BUILD_BENCH=OFF
# The soundness property runs 5000 scenarios in the release build above, 400 under the sanitizers;
# the multi-agile property 100 per family above, 30 under them (it took 4 min at 100).
MITL_SOUNDNESS_RUNS=400 MITL_ONLINE_RUNS=150 MITL_MULTI_AGILE_RUNS=30 MITL_RESTART_RUNS=60 MITL_JOURNAL_RUNS=15 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest -E '_smoke$' --test-dir "$MITL_ROOT/build-asan" -L unit --output-on-failure -j "$MITL_JOBS" --timeout 900

echo "== fuzz targets (libFuzzer, short runs)"
# wire_fuzz decodes DDS payloads as a rogue participant could send them: it needs the transport.
CC=clang CXX=clang++ MITL_TARGETS="campaign_fuzz formula_fuzz journal_fuzz scenario_fuzz trace_fuzz wire_fuzz" mitl_build "$MITL_ROOT/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMITL_FUZZ=ON \
  -DMITL_WITH_DDS=ON -DMITL_BUILD_BENCH=OFF
ctest --test-dir "$MITL_ROOT/build-fuzz" -R '_smoke$' --output-on-failure --timeout 300
echo "== all tests passed"
