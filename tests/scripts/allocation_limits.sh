#!/usr/bin/env bash
# The shipped allocation-under-limits sweep: every case runs, no delivered wheel speed ever exceeds its limit
# (checked by scripts/limits/table.py check inside the script), and the regenerated tables equal the committed
# results/allocation_under_limits/ files byte for byte.
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src"
FTCSIM=$bin bash scripts/allocation-under-limits.sh "$work/out"
for f in table.md table.csv runs.csv; do
  cmp "$work/out/$f" "results/allocation_under_limits/$f" || { echo "FAIL: $f differs from the committed results/allocation_under_limits/$f"; exit 1; }
done
echo "allocation_under_limits: regenerated tables equal the committed ones"
