#!/usr/bin/env bash
#SBATCH --job-name=ftcsim-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
# Runs one shard of a sweep per Slurm array task, then merges. Submit both steps:
#
#   N=16
#   jid=$(sbatch --parsable --array=1-$N scripts/sweep-slurm.sh SWEEP.yaml OUT)
#   sbatch --dependency=afterok:$jid scripts/sweep-slurm.sh --merge OUT $N
#
# Any array range works (--array=0-15 too): shard I = task id - SLURM_ARRAY_TASK_MIN + 1 of
# N = SLURM_ARRAY_TASK_COUNT. FTCSIM names the binary (default: build/ftcsim beside this script).
# A shard whose cases partly failed exits 0 so that the merge still runs; the merge exits 4 then. A requeued
# task resumes its interrupted shard (ftcsim sweep --resume).
set -euo pipefail
bin=${FTCSIM:-$(cd "$(dirname "$0")/.." && pwd)/build/ftcsim}
[[ -x $bin ]] || bin=${SLURM_SUBMIT_DIR:-.}/build/ftcsim

if [[ ${1:-} == --merge ]]; then
  [[ $# -eq 3 ]] || { echo "usage: $0 --merge OUT N" >&2; exit 2; }
  out=$2
  n=$3
  dirs=()
  for i in $(seq 1 "$n"); do dirs+=("$out/shard-$i"); done
  exec "$bin" merge "${dirs[@]}" --out "$out"
fi

[[ $# -eq 2 ]] || { echo "usage: sbatch --array=1-N $0 SWEEP.yaml OUT" >&2; exit 2; }
sweep=$1
out=$2
: "${SLURM_ARRAY_TASK_ID:?not inside a Slurm array job (submit with sbatch --array=1-N)}"
: "${SLURM_ARRAY_TASK_COUNT:?not inside a Slurm array job}"
min=${SLURM_ARRAY_TASK_MIN:-1}
index=$((SLURM_ARRAY_TASK_ID - min + 1))
count=$SLURM_ARRAY_TASK_COUNT
if ((index < 1 || index > count)); then
  echo "error: array task $SLURM_ARRAY_TASK_ID is outside $min..$((min + count - 1))" >&2
  exit 2
fi
mkdir -p "$out"
# A task that was requeued (preempted, node failure) continues where it stopped.
resume=()
[[ -e $out/shard-$index/.sweep-partial/inputs.json ]] && resume=(--resume)
"$bin" sweep "$sweep" -q --jobs "${SLURM_CPUS_PER_TASK:-1}" --shard "$index/$count" --out "$out/shard-$index" \
  "${resume[@]}" || [[ $? -eq 4 ]]
