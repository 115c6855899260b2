#!/usr/bin/env bash
# Regenerates results/paper/ from scenarios/paper/: the assumption searches, the paper's Tables 1-4 as
# ftcsim computes them, the comparison with the published values and the check of the paper's claims.
# and the figures (results/paper/figures/, gnuplot). Byte-identical on every run.
# Usage: scripts/reproduce-paper.sh [OUT_DIR]   (default results/paper; FTCSIM_NO_FIGURES=1 skips the figures)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/paper}
bin=${FTCSIM:-build/ftcsim}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
if [[ $out == results/paper ]]; then
  for t in 1 3 4 1wide 3wide; do python3 scripts/paper/paper.py search "$t" "$bin"; done
fi
"$bin" sweep scenarios/paper/table12.yaml -q --per-run --timeseries --out "$runs/table12"
"$bin" sweep scenarios/paper/table3.yaml -q --per-run --timeseries --out "$runs/table3"
"$bin" sweep scenarios/paper/table4.yaml -q --per-run --timeseries --out "$runs/table4"
python3 scripts/paper/paper.py tables "$runs" "$out"
if [[ ${FTCSIM_NO_FIGURES:-0} != 1 ]]; then
  python3 scripts/plot/figures.py paper "$runs" "$out/figures"
fi
[[ $out != results/paper ]] || python3 scripts/paper/paper.py docs "$out"
