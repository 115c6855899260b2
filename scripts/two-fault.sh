#!/usr/bin/env bash
# Regenerates results/two_fault/ (docs/two-fault-control.md): line of sight vs guidance: unicycle on every
# configuration x failed pair, for a set-point, the circle of Table 4 and a set-point at 10 rad/s wheel limits
# and on 12 smaller circles (scenarios/sweeps/two_fault_*.yaml); the line-of-sight axis comparison against the paper's Tables 3-4; the
# figures; and the generated blocks of README.md and docs/two-fault-control.md. Fails unless the promised numbers
# hold. Byte-identical on every run.
# Usage: scripts/two-fault.sh [OUT_DIR]   (default results/two_fault; FTCSIM_NO_FIGURES=1 skips the figures)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/two_fault}
bin=${FTCSIM:-build/ftcsim}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
for task in setpoint circle saturation; do
  "$bin" sweep "scenarios/sweeps/two_fault_$task.yaml" -q --per-run --timeseries --out "$runs/$task"
done
"$bin" sweep scenarios/sweeps/two_fault_small_circles.yaml -q --out "$runs/small_circles"   # runs.csv is enough
python3 scripts/two_fault/report.py los-axis "$bin" "$runs"
mkdir -p "$out"
python3 scripts/two_fault/report.py tables "$runs" "$out"
python3 scripts/two_fault/report.py check "$out"
if [[ ${FTCSIM_NO_FIGURES:-0} != 1 ]]; then
  python3 scripts/two_fault/report.py figures "$runs" "$out/figures"
fi
[[ $out != results/two_fault ]] || python3 scripts/two_fault/report.py readme "$out"
