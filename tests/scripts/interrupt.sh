#!/usr/bin/env bash
# SIGINT / SIGTERM during a long run (and a sweep) leave no partial or temporary file, and earlier results
# in the output directory survive unchanged.
set -uo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenario=$src/scenarios/paper/table12_base.yaml
fail=0

check_dir() {  # DIR BEFORE LABEL
  if find "$1" -name '.*.tmp.*' | grep -q .; then
    echo "FAIL $3: temporary files left: $(find "$1" -name '.*.tmp.*')"
    fail=1
  fi
  if ! diff -r "$2" "$1" >/dev/null; then
    echo "FAIL $3: earlier results changed"
    diff -r "$2" "$1" | head -5
    fail=1
  fi
}

for sig in INT TERM; do
  out=$work/run_$sig
  "$bin" run "$scenario" -q --out "$out" || { echo "FAIL: first run"; exit 1; }
  cp -r "$out" "$work/before_$sig"
  # About 10 s with the time series: interrupted after 1 s, mid-stream.
  "$bin" run "$scenario" -q --timeseries --set simulation.dt=6.5e-06 --out "$out" &
  pid=$!
  sleep 1
  kill -$sig $pid
  wait $pid
  rc=$?
  want=$((128 + $(kill -l $sig)))
  [[ $rc -eq $want ]] || { echo "FAIL run SIG$sig: exit $rc, want $want"; fail=1; }
  check_dir "$out" "$work/before_$sig" "run SIG$sig"
  [[ $fail -eq 0 ]] && echo "run SIG$sig: exit $rc, no partial file, earlier results intact"
done

# A sweep interrupted while its cases write per-run files.
out=$work/sweep
"$bin" sweep "$src/scenarios/paper/table12.yaml" -q --out "$out" || { echo "FAIL: first sweep"; exit 1; }
cp -r "$out" "$work/before_sweep"
"$bin" sweep "$src/bench/sweep_200.yaml" -q --jobs 2 --set simulation.dt=0.0001 --out "$out" &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 ]] || { echo "FAIL sweep SIGINT: exit $rc, want 130"; fail=1; }
check_dir "$out" "$work/before_sweep" "sweep SIGINT"
[[ $fail -eq 0 ]] && echo "sweep SIGINT: exit $rc, runs.csv/runs.json unchanged"
exit $fail
