#!/usr/bin/env bash
# The shipped two-fault sweeps: every case runs, the promised numbers hold (scripts/two_fault/report.py check,
# run inside scripts/two-fault.sh), and the regenerated tables equal the committed results/two_fault/ files
# byte for byte.
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src"
FTCSIM=$bin FTCSIM_NO_FIGURES=1 bash scripts/two-fault.sh "$work/out"
for f in setpoint.csv circle.csv saturation.csv symmetry.csv los_axis.csv summary.md cases.md; do
  cmp "$work/out/$f" "results/two_fault/$f" || { echo "FAIL: $f differs from the committed results/two_fault/$f"; exit 1; }
done
echo "two_fault: regenerated tables equal the committed ones"
