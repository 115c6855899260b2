#!/usr/bin/env bash
# Regenerates results/allocation_under_limits/ from scenarios/sweeps/allocation_under_limits.yaml: every fault
# set x 7 allocation methods x wheel-speed limits {unlimited, 20, 10} rad/s. Checks that every case ran and
# that no delivered wheel speed exceeds its limit, writes runs.csv, table.csv and table.md, and refreshes the
# README's table. Byte-identical on every run.
# Usage: scripts/allocation-under-limits.sh [OUT_DIR]   (default results/allocation_under_limits)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/allocation_under_limits}
bin=${FTCSIM:-build/ftcsim}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
"$bin" sweep scenarios/sweeps/allocation_under_limits.yaml -q --out "$runs/sweep"
python3 scripts/limits/table.py check "$runs/sweep"
mkdir -p "$out"
python3 scripts/limits/table.py "$runs/sweep" "$out"
cp "$runs/sweep/runs.csv" "$out/runs.csv.tmp" && mv "$out/runs.csv.tmp" "$out/runs.csv"
[[ $out != results/allocation_under_limits ]] || python3 scripts/limits/table.py readme "$out"
