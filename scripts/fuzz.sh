#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build/fuzz and runs one of them.
#   scripts/fuzz.sh                 # lists the targets
#   scripts/fuzz.sh NAME [libFuzzer args...]   e.g. scripts/fuzz.sh mavlink_parser -runs=10000000
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh --no-build
CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMORPHNAV_BUILD_FUZZ=ON -DMORPHNAV_BUILD_TESTS=OFF -DMORPHNAV_BUILD_BENCH=OFF >&2
if [ $# -eq 0 ]; then
  grep -rho 'morphnav_add_fuzzer([a-z_0-9]*' fuzz | sed 's/morphnav_add_fuzzer(//'
  exit 0
fi
name="$1"; shift
cmake --build build/fuzz -j2 --target "$name" >&2
corpus_dir="build/fuzz/corpus/$name"
mkdir -p "$corpus_dir"
seed_dir=$(find fuzz -type d -path "*corpus/$name" | head -1)
exec "build/fuzz/$(find build/fuzz -name "$name" -type f -executable -printf '%P\n' | head -1)" \
  "$corpus_dir" ${seed_dir:+"$seed_dir"} "$@"
