#!/usr/bin/env bash
# Regenerates results/dynamic/ (docs/dynamics.md, "Faults in a world that slips"): the dynamic plant's fault
# study on the Table 1 circle and the 2 m square, each a sweep of fault type (weak at 30 % torque, free_rolling,
# locked) x wheel x allocation (pinv, weighted_pinv, wls, column_removal) x the health the allocator is told x
# the plant's wheel radius {0.05, 0.051} m, and its kinematic answer. Checks that every case ran and every plant
# step converged, writes table.csv and summary.md, keeps each sweep's runs.csv, and refreshes the README's table.
# Then detection in a world that slips (docs/fdi.md, "On the dynamic plant"): the dynamic_fdi_{healthy,dead,weak}
# sweeps, checked against their promises, written to detection.csv, weak.csv and detection.md, and the generated
# block of docs/fdi.md refreshed. Byte-identical on every run.
# Usage: scripts/dynamic.sh [OUT_DIR]   (default results/dynamic; FTCSIM_FDI_SEEDS=N runs only the detection
# study, with N seeds instead of 100, checks its promises scaled to N, and never touches README.md or docs/)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/dynamic}
bin=${FTCSIM:-build/ftcsim}
seeds=${FTCSIM_FDI_SEEDS:-100}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
[[ $seeds =~ ^[1-9][0-9]*$ ]] || { echo "error: FTCSIM_FDI_SEEDS=$seeds: expected a positive integer" >&2; exit 2; }
runs=$(mktemp -d)
trap 'rm -rf "$runs" scenarios/sweeps/.dynamic_fdi_*.$$.yaml' EXIT
mkdir -p "$out"

# Detection: the three sweeps, and per load of the weak sweep one healthy run with its time series (the torques the
# weak motor must still meet).
for task in healthy dead weak; do
  sweep=scenarios/sweeps/dynamic_fdi_$task.yaml
  if [[ $seeds != 100 ]]; then  # the same sweep with fewer seeds, beside the original so that base paths resolve
    sweep=scenarios/sweeps/.dynamic_fdi_$task.$$.yaml
    sed "s/seed: {count: 100, first: 1}/seed: {count: $seeds, first: 1}/" "scenarios/sweeps/dynamic_fdi_$task.yaml" >"$sweep"
  fi
  "$bin" sweep "$sweep" -q --out "$runs/$task"
done
grep -E '^    - \{type: dynamic, mass: ' scenarios/sweeps/dynamic_fdi_weak.yaml | sed -E 's/^    - //; s/\}  *#.*$/}/' |
  while IFS= read -r plant; do
    mass=$(sed -E 's/.*mass: ([0-9.]+).*/\1/' <<<"$plant")
    "$bin" run scenarios/dynamic/circle_estimated.yaml -q --set 'faults=[]' --set "plant=$plant" \
      --set simulation.duration=25 --timeseries --out "$runs/load_$mass"
  done
python3 scripts/dynamic/detection.py tables "$runs" "$out"
python3 scripts/dynamic/detection.py check "$out" "$seeds"
if [[ $seeds != 100 ]]; then exit 0; fi
[[ $out != results/dynamic ]] || python3 scripts/dynamic/detection.py readme "$out"

# The fault study.
sweeps=(dynamic_circle dynamic_square dynamic_circle_kinematic dynamic_square_kinematic)
for s in "${sweeps[@]}"; do
  "$bin" sweep "scenarios/sweeps/$s.yaml" -q --out "$runs/$s"
done
python3 scripts/dynamic/table.py check "${sweeps[@]/#/$runs/}"
python3 scripts/dynamic/table.py "$out" "${sweeps[@]/#/$runs/}"
for s in "${sweeps[@]}"; do
  cp "$runs/$s/runs.csv" "$out/.runs_${s#dynamic_}.csv.tmp" && mv "$out/.runs_${s#dynamic_}.csv.tmp" "$out/runs_${s#dynamic_}.csv"
done
[[ $out != results/dynamic ]] || python3 scripts/dynamic/table.py readme "$out"
