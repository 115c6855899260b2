#!/usr/bin/env bash
# Regenerates results/dynamic/ (docs/dynamics.md, "Faults in a world that slips"): the dynamic plant's fault
# study on the Table 1 circle and the 2 m square, each a sweep of fault type (weak at 30 % torque, free_rolling,
# locked) x wheel x allocation (pinv, weighted_pinv, wls, column_removal) x the health the allocator is told x
# the plant's wheel radius {0.05, 0.051} m, and its kinematic answer. Checks that every case ran and every plant
# step converged, writes table.csv and summary.md, keeps each sweep's runs.csv, and refreshes the README's table.
# Byte-identical on every run.
# Usage: scripts/dynamic.sh [OUT_DIR]   (default results/dynamic)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/dynamic}
bin=${FTCSIM:-build/ftcsim}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
sweeps=(dynamic_circle dynamic_square dynamic_circle_kinematic dynamic_square_kinematic)
for s in "${sweeps[@]}"; do
  "$bin" sweep "scenarios/sweeps/$s.yaml" -q --out "$runs/$s"
done
python3 scripts/dynamic/table.py check "${sweeps[@]/#/$runs/}"
mkdir -p "$out"
python3 scripts/dynamic/table.py "$out" "${sweeps[@]/#/$runs/}"
for s in "${sweeps[@]}"; do
  cp "$runs/$s/runs.csv" "$out/.runs_${s#dynamic_}.csv.tmp" && mv "$out/.runs_${s#dynamic_}.csv.tmp" "$out/runs_${s#dynamic_}.csv"
done
[[ $out != results/dynamic ]] || python3 scripts/dynamic/table.py readme "$out"
