#!/usr/bin/env bash
# scripts/benchmark.sh regenerates results/benchmark/ byte for byte, and the numbers it promises hold: the
# fault-tolerant methods beat the fault-unaware pinv on every complete fault. Usage: benchmark.sh BIN SOURCE_DIR
set -uo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src" || exit 1
FTCSIM=$bin scripts/benchmark.sh "$work/b" || { echo "FAIL scripts/benchmark.sh"; exit 1; }
if ! diff -r "$work/b" results/benchmark; then
  echo "FAIL results/benchmark/ differs from a fresh run (run scripts/benchmark.sh and commit it)"
  exit 1
fi
/usr/bin/python3 - "$work/b/table.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 13 * 6, len(rows)
by = {(r["scenario"], r["method"]): float(r["rms_pose_m"]) for r in rows}
for s in ("02_dead_front_left", "03_dead_front_right", "06_side_pair", "07_diagonal_pair", "10_estimated_health"):
    for m in ("weighted_pinv", "cgi", "wls", "direct"):
        assert by[(s, m)] < by[(s, "pinv")], (s, m)
# no fault: every method is the same map, B^+ (pinv ignores the health, which is all ones)
assert len({by[("01_no_fault", m)] for m in ("pinv", "weighted_pinv", "cgi", "wls", "direct")}) == 1
print("benchmark: tables match and the promised numbers hold")
PY
