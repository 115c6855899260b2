#!/usr/bin/env bash
# Runs a sweep as N shards under GNU parallel (locally, or on remote hosts with parallel's -S), then merges
# them into OUT/runs.csv, runs.jsonl and sweep.json, byte-identical to one unsharded `ftcsim sweep`.
#
#   scripts/sweep-parallel.sh SWEEP.yaml OUT [N]          # N defaults to the number of cores
#   FTCSIM=/path/to/ftcsim scripts/sweep-parallel.sh ...   # another binary (default: build/ftcsim)
#
# Each shard runs single-threaded (--jobs 1); parallel runs N of them at once. Exit code: that of
# `ftcsim merge` (0 ok, 4 when some cases failed), or the first shard's error.
set -euo pipefail
if [[ $# -lt 2 ]]; then
  sed -n '2,10p' "$0" >&2
  exit 2
fi
sweep=$1
out=$2
n=${3:-$(nproc)}
bin=${FTCSIM:-$(cd "$(dirname "$0")/.." && pwd)/build/ftcsim}
command -v parallel >/dev/null || { echo "error: GNU parallel is not installed (Debian package 'parallel')" >&2; exit 2; }
mkdir -p "$out"
# Exit code 4 (some cases failed) still leaves complete shard files: let the merge report it.
shard() {
  "$1" sweep "$2" -q --jobs 1 --shard "$3/$4" --out "$5/shard-$3" || [[ $? -eq 4 ]]
}
export -f shard
parallel --will-cite --halt now,fail=1 shard "$bin" "$sweep" {} "$n" "$out" ::: $(seq 1 "$n")
dirs=()
for i in $(seq 1 "$n"); do dirs+=("$out/shard-$i"); done
"$bin" merge "${dirs[@]}" --out "$out"
