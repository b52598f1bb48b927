# Shared by deploy/test.sh and deploy/demo.sh: install what is missing, configure, build.
# Sourced, not executed.
set -euo pipefail
MITL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MITL_BUILD="${MITL_BUILD:-$MITL_ROOT/build}"
MITL_JOBS="${MITL_JOBS:-$(nproc)}"

MITL_PACKAGES=(
  build-essential cmake ninja-build clang libclang-rt-14-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libspdlog-dev libfmt-dev libeigen3-dev
  libfastrtps-dev libfastcdr-dev libtinyxml2-dev fastddsgen fastdds-tools cyclonedds-dev cyclonedds-tools
  zlib1g-dev iproute2 nftables procps python3 openssl
  chromium fonts-dejavu-core ccache
)

mitl_install_deps() {
  local missing=()
  for p in "${MITL_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then return 0; fi
  echo "== installing: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# mitl_build DIR [cmake args...]; MITL_TARGETS (optional) limits what is built.
mitl_build() {
  local dir="$1"; shift
  # ccache: a rebuild of what did not change (another clone, a CI run after a small change)
  # costs a cache lookup, not a compile. Hashed on paths relative to the clone, so any clone
  # of the tree hits; MITL_NO_CCACHE=1 compiles everything.
  local launcher=()
  if [ -z "${MITL_NO_CCACHE:-}" ] && command -v ccache >/dev/null; then
    export CCACHE_BASEDIR="$MITL_ROOT" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-8G}"
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S "$MITL_ROOT" -B "$dir" -G Ninja "${launcher[@]}" "$@" >/dev/null
  # shellcheck disable=SC2086
  cmake --build "$dir" -j "$MITL_JOBS" ${MITL_TARGETS:+--target $MITL_TARGETS}
}
