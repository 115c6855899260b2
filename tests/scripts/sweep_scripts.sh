#!/usr/bin/env bash
# The shard scripts with N = 3 reproduce the unsharded sweep byte for byte. Slurm's array variables are
# set by hand, as sbatch would, for both 1-based and 0-based arrays.
set -euo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sweep=$src/scenarios/sweeps/one_fault_all_wheels.yaml
"$bin" sweep "$sweep" -q --out "$work/ref"

FTCSIM=$bin "$src/scripts/sweep-parallel.sh" "$sweep" "$work/par" 3
cmp "$work/ref/runs.csv" "$work/par/runs.csv"
cmp "$work/ref/runs.jsonl" "$work/par/runs.jsonl"
cmp "$work/ref/sweep.json" "$work/par/sweep.json"
echo "sweep-parallel.sh: N=3 merged output is byte-identical"

for min in 1 0; do
  out=$work/slurm$min
  for t in 0 1 2; do
    SLURM_ARRAY_TASK_ID=$((min + t)) SLURM_ARRAY_TASK_MIN=$min SLURM_ARRAY_TASK_COUNT=3 FTCSIM=$bin \
      "$src/scripts/sweep-slurm.sh" "$sweep" "$out"
  done
  FTCSIM=$bin "$src/scripts/sweep-slurm.sh" --merge "$out" 3
  cmp "$work/ref/runs.csv" "$out/runs.csv"
  cmp "$work/ref/runs.jsonl" "$out/runs.jsonl"
  cmp "$work/ref/sweep.json" "$out/sweep.json"
  echo "sweep-slurm.sh: array $min..$((min + 2)) merged output is byte-identical"
done
# A task id outside the array is refused.
if SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 FTCSIM=$bin \
  "$src/scripts/sweep-slurm.sh" "$sweep" "$work/x" 2>/dev/null; then
  echo "FAIL: task 7 of 1..3 was accepted" >&2
  exit 1
fi
echo "sweep-slurm.sh: out-of-range task refused"
