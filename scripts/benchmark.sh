#!/usr/bin/env bash
# Regenerates results/benchmark/ (docs/python.md, "The benchmark"): every scenario of scenarios/benchmark/ with
# every built-in allocation method, their figures, the score per method, and the README's generated block.
# Byte-identical on every run. Usage: scripts/benchmark.sh [OUT_DIR]   (default results/benchmark; another
# directory leaves README.md alone)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/benchmark}
bin=${FTCSIM:-build/ftcsim}
[[ -x $bin ]] || { echo "error: $bin not found; build first (scripts/build.sh)" >&2; exit 2; }
readme=()
[[ $out != results/benchmark ]] || readme=(--readme)
/usr/bin/python3 scripts/benchmark/report.py "$bin" "$out" "${readme[@]}"
