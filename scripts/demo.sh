#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the built-in demo (the paper's
# experiment on cast_arena with both policies: `morphnav demo`).
# Extra arguments are passed to the command.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/bootstrap.sh --target morphnav
# The run directories (summary.json, trajectory.csv, log.mcap, report.html) go to build/demo
# unless the arguments name another --out.
case " $* " in
  *" --out "*|*" --out="*) exec build/release/apps/morphnav demo "$@" ;;
  *) exec build/release/apps/morphnav demo --out build/demo "$@" ;;
esac
