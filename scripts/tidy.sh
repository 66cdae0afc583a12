#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy) over the sources of build/release's compile_commands.json.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/release/compile_commands.json ] || scripts/bootstrap.sh
files=$(git ls-files 'src/*.cpp' 'apps/*.cpp' | grep -v '/mcu_firmware/' || true)
clang-tidy -p build/release --quiet $files
