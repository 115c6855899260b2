#!/usr/bin/env bash
# Figures from ftcsim time series, drawn with gnuplot (PNG and SVG; the same bytes for the same inputs).
#   scripts/plot-figures.sh RUN_DIR [OUT_DIR]       one `ftcsim run --timeseries --out RUN_DIR`: path, errors and
#                                                   wheel speeds into OUT_DIR (default RUN_DIR/figures)
#   scripts/plot-figures.sh RUN_DIR... --out DIR    several runs overlaid: paths, errors, wheel speeds
#   scripts/reproduce-paper.sh                      regenerates the paper's figures into results/paper/figures/
set -euo pipefail
[[ $# -ge 1 ]] || { sed -n '2,7p' "$0" >&2; exit 2; }
exec python3 "$(dirname "$0")/plot/figures.py" run "$@"
