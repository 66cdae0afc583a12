#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the built-in demo (the paper's
# experiment on cast_arena with both policies: `morphnav demo`).
# Extra arguments are passed to the command.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh --target morphnav
exec build/release/apps/morphnav demo "$@"
