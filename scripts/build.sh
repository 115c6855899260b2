#!/usr/bin/env bash
# Configures and builds ftcsim (Release) into build/.
# Usage: scripts/build.sh [--tool] [extra cmake -D options]
#   --tool   build only the command-line tool build/ftcsim (what scripts/main.sh needs), not the tests and benchmarks
set -euo pipefail
cd "$(dirname "$0")/.."
target=()
if [[ ${1:-} == --tool ]]; then target=(--target ftcsim); shift; fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)" "${target[@]}"
