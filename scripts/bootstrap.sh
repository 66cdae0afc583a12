#!/usr/bin/env bash
# Installs what morphnav needs on Debian (idempotent: apt-get update runs only when a package is
# missing) and configures + builds one build tree.
#
#   scripts/bootstrap.sh [--build-dir DIR] [--type Release|Debug|RelWithDebInfo] [--sanitize]
#                        [--werror] [--no-build] [--target TARGET]... [--browser]
#
# --browser: also Debian's Chromium, which the report's browser test drives (scripts/test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=""
build_type=Release
sanitize=OFF
werror=OFF
do_build=1
browser=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --type) build_type="$2"; shift 2 ;;
    --sanitize) sanitize=ON; shift ;;
    --werror) werror=ON; shift ;;
    --no-build) do_build=0; shift ;;
    --target) targets+=(--target "$2"); shift 2 ;;
    --browser) browser=1; shift ;;
    *) echo "bootstrap: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ -z "$build_dir" ]; then
  if [ "$sanitize" = ON ]; then build_dir=build/asan; else build_dir=build/release; fi
fi

# Debian packages (one list for the whole project; see README "Dependencies").
packages=(
  build-essential cmake ninja-build clang libclang-rt-14-dev pkg-config
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libssl-dev
  liboctomap-dev libdynamicedt3d-dev libnanoflann-dev
  libboost-graph-dev libompl-dev libboost-serialization-dev libboost-filesystem-dev
  libboost-system-dev
  libopencv-dev libceres-dev
  libzstd-dev liblz4-dev zlib1g-dev
  nodejs npm
)
if [ "$browser" = 1 ]; then packages+=(chromium); fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    # A tool that is on PATH from another source (e.g. a preinstalled node) counts as present.
    case "$p" in
      nodejs) command -v node >/dev/null 2>&1 && continue ;;
      npm) command -v npm >/dev/null 2>&1 && continue ;;
      cmake) command -v cmake >/dev/null 2>&1 && continue ;;
    esac
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# npm packages, from the committed lock files (nothing is fetched at build or run time after
# this): the report page's build (three.js, uPlot, esbuild; playwright-core for its browser
# test) and the test-only interop peers (node-mavlink, @mcap/core, @foxglove/schemas, ajv).
# Re-installed when a lock file is newer than its node_modules.
for dir in web/report tests/interop; do
  if [ ! -d "$dir/node_modules" ] || [ "$dir/package-lock.json" -nt "$dir/node_modules" ]; then
    (cd "$dir" && npm ci --no-audit --no-fund >&2 && touch node_modules)
  fi
done

[ "$do_build" = 1 ] || exit 0

generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build_dir/Makefile" ]; then generator=(-G Ninja); fi
cmake -S . -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="$build_type" \
  -DMORPHNAV_SANITIZE="$sanitize" -DMORPHNAV_WERROR="$werror" >&2
cmake --build "$build_dir" -j2 "${targets[@]}" >&2
