#!/usr/bin/env bash
# Regenerates results/fdi/ (docs/fdi.md): fault detection and health estimation from noisy encoders on the
# circle (scenarios/sweeps/fdi_{detection,healthy,monte_carlo}.yaml), the tables, and the generated blocks of
# README.md and docs/fdi.md. Fails unless the promised numbers hold. Byte-identical on every run.
# Usage: scripts/fdi.sh [OUT_DIR]   (default results/fdi; FTCSIM_FDI_SEEDS=N runs N seeds instead of 100,
# checks the promises scaled to N, and never touches README.md or docs/)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/fdi}
bin=${FTCSIM:-build/ftcsim}
seeds=${FTCSIM_FDI_SEEDS:-100}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
[[ $seeds =~ ^[1-9][0-9]*$ ]] || { echo "error: FTCSIM_FDI_SEEDS=$seeds: expected a positive integer" >&2; exit 2; }
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
for task in detection healthy monte_carlo; do
  sweep=scenarios/sweeps/fdi_$task.yaml
  if [[ $seeds != 100 ]]; then  # the same sweep with fewer seeds, beside the original so that base paths resolve
    sweep=scenarios/sweeps/.fdi_$task.$$.yaml
    sed "s/seed: {count: 100, first: 1}/seed: {count: $seeds, first: 1}/" "scenarios/sweeps/fdi_$task.yaml" >"$sweep"
    trap 'rm -rf "$runs" scenarios/sweeps/.fdi_*.$$.yaml' EXIT
  fi
  "$bin" sweep "$sweep" -q --out "$runs/$task"
done
mkdir -p "$out"
python3 scripts/fdi/report.py tables "$runs" "$out"
python3 scripts/fdi/report.py check "$out" "$seeds"
[[ $out != results/fdi || $seeds != 100 ]] || python3 scripts/fdi/report.py readme "$out"
