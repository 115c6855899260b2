#!/usr/bin/env bash
# Regenerates the paper's tables into a scratch directory and compares them with the committed
# results/paper/ files (1e-9 relative): a change to the model shows up as a failing test and a diff.
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src"
FTCSIM=$bin FTCSIM_NO_FIGURES=1 bash scripts/reproduce-paper.sh "$work" >/dev/null
python3 scripts/paper/paper.py check results/paper "$work"
