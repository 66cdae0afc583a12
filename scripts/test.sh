#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds with warnings as errors, runs every
# test (CTest), then rebuilds the parser and simulator tests with ASan + UBSan and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

scripts/bootstrap.sh --werror --browser
ctest --test-dir build/release --output-on-failure -j2 --timeout 600

# Sanitizer pass: only the tests labelled `sanitize` (parsers, codecs, simulator).
scripts/bootstrap.sh --sanitize --werror --type RelWithDebInfo --target morphnav_sanitize_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan --output-on-failure -j2 -L sanitize --timeout 600

echo "test.sh: all passed in $(( $(date +%s) - start )) s"
