#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the shipped one-fault example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh >/dev/null
build/ftcsim run scenarios/examples/circle_one_fault_weighted.yaml
