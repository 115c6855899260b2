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

# A sweep interrupted by SIGINT: the complete files of the earlier sweep in that directory stay as they were;
# the interrupted one's rows wait in .sweep-partial/ for --resume, which finishes it byte-identical to a run
# that was never interrupted.
# The step is chosen so that the sweep lasts about 3 s on this binary (a sanitizer build is 10-20 times slower than
# Release): long enough to be interrupted after 1 s, and no longer than that needs.
sweep=$src/bench/sweep_200.yaml
t0=$(date +%s%N)
"$bin" sweep "$sweep" -q --jobs 2 --set simulation.dt=0.001 --out "$work/ref" || { echo "FAIL: reference sweep"; exit 1; }
probe_ms=$((($(date +%s%N) - t0) / 1000000))
# The largest step, of those that divide the duration, at which it takes about 3 s or more.
dt=$(python3 -c "print(next((d for d in ('0.001', '0.0005', '0.00025', '0.0002', '0.0001', '0.00005', '0.000025') if float(d) <= 1e-3 * $probe_ms / 3000), '0.00002'))")
slow=(--set simulation.dt=$dt)
echo "sweep at dt 0.001 took $probe_ms ms: the interrupted sweeps run at dt $dt"
if [[ $dt != 0.001 ]]; then
  rm -rf "$work/ref"
  "$bin" sweep "$sweep" -q --jobs 2 "${slow[@]}" --out "$work/ref" || { echo "FAIL: reference sweep"; exit 1; }
fi
same_as_ref() {  # DIR LABEL
  for f in runs.csv runs.jsonl sweep.json; do
    cmp -s "$work/ref/$f" "$1/$f" || { echo "FAIL $2: $f differs from the uninterrupted sweep"; fail=1; }
  done
  if [[ -e $1/.sweep-partial ]] || find "$1" -name '.*.tmp.*' | grep -q .; then
    echo "FAIL $2: partial or temporary files left after the resumed sweep"
    fail=1
  fi
}
out=$work/sweep
"$bin" sweep "$src/scenarios/paper/table12.yaml" -q --out "$out" || { echo "FAIL: first sweep"; exit 1; }
cp -r "$out" "$work/before_sweep"
"$bin" sweep "$sweep" -q --jobs 2 "${slow[@]}" --out "$out" &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
[[ $rc -eq 130 ]] || { echo "FAIL sweep SIGINT: exit $rc, want 130"; fail=1; }
if find "$out" -name '.*.tmp.*' | grep -q .; then echo "FAIL sweep SIGINT: temporary files left"; fail=1; fi
if ! diff -r -x .sweep-partial "$work/before_sweep" "$out" >/dev/null; then
  echo "FAIL sweep SIGINT: the earlier sweep's files changed"
  fail=1
fi
[[ -s $out/.sweep-partial/inputs.json ]] || { echo "FAIL sweep SIGINT: nothing kept to resume"; fail=1; }
"$bin" sweep "$sweep" -q --jobs 2 "${slow[@]}" --out "$out" --resume || { echo "FAIL: resume after SIGINT"; fail=1; }
same_as_ref "$out" "sweep SIGINT + --resume"
[[ $fail -eq 0 ]] && echo "sweep SIGINT: exit $rc, earlier files unchanged; --resume gives the uninterrupted files"

# Rows reach the partial files at least once a second (kRowsFlushInterval), though they fill far less than the
# 64 kB buffer: cases run one at a time (--batch off, --jobs 1) at a step chosen from one timed case so that each
# takes 0.4 to 1 s (so that the few rows done by then, about 1 kB each, cannot fill the buffer), SIGINT after 3.5 s.
out=$work/flush
one_case() {  # ms of a one-case shard at --set ARG
  local t0=$(date +%s%N)
  "$bin" sweep "$sweep" -q --jobs 1 --batch off --shard 1/200 --set "$1" --out "$work/one" >/dev/null 2>&1
  rm -rf "$work/one"
  echo $((($(date +%s%N) - t0) / 1000000))
}
start_ms=$(one_case simulation.duration=0.01)
case_ms=$(($(one_case simulation.dt=0.0001) - start_ms))
dt_flush=$(python3 -c "print(next((d for d in ('0.001', '0.0005', '0.00025', '0.0002', '0.0001', '0.00005', '0.000025', '0.00001', '0.000005') if float(d) <= 1e-4 * max($case_ms, 1) / 400), '0.0000025'))")
"$bin" sweep "$sweep" -q --jobs 1 --batch off --set simulation.dt=$dt_flush --out "$out" &
pid=$!
sleep 3.5
kill -INT $pid
wait $pid
rows=$(($(wc -l <"$out/.sweep-partial/runs.csv") - 1))
[[ $rows -ge 1 ]] || { echo "FAIL sweep SIGINT after 3.5 s at dt $dt_flush: no finished row in the partial runs.csv"; fail=1; }
[[ $fail -eq 0 ]] && echo "sweep SIGINT after 3.5 s, cases at dt $dt_flush (one at dt 0.0001: $case_ms ms): $rows finished rows kept for --resume"

# 200 threads writing per-run files at once, more temporaries than the fixed 256-slot registry of earlier
# versions held (which left 19 and 49 behind in two tries): SIGTERM leaves none of them.
out=$work/many
"$bin" sweep "$sweep" -q --jobs 200 --per-run --timeseries --set simulation.dt=0.001 --out "$out" &
pid=$!
sleep 1.5
kill -TERM $pid
wait $pid
rc=$?
[[ $rc -eq 143 ]] || { echo "FAIL sweep --jobs 200 SIGTERM: exit $rc, want 143"; fail=1; }
if find "$out" -name '.*.tmp.*' | grep -q .; then
  echo "FAIL sweep --jobs 200 SIGTERM: $(find "$out" -name '.*.tmp.*' | wc -l) temporary files left"
  fail=1
fi
[[ $fail -eq 0 ]] && echo "sweep --jobs 200 --per-run SIGTERM: exit $rc, no temporary file left"

# SIGKILL at random points (the delays are printed, to repeat a failure), then --resume; a killed resume is
# resumed again.
for i in 1 2 3; do
  out=$work/kill$i
  for attempt in 1 2; do
    delay=$(printf '0.%02d' $((20 + RANDOM % 80)))
    resume=()
    [[ -e $out/.sweep-partial/inputs.json ]] && resume=(--resume)
    "$bin" sweep "$sweep" -q --jobs 2 "${slow[@]}" --out "$out" "${resume[@]}" &
    pid=$!
    sleep "$delay"
    kill -KILL $pid 2>/dev/null
    wait $pid 2>/dev/null
    echo "SIGKILL $i.$attempt after ${delay} s"
  done
  resume=()
  [[ -e $out/.sweep-partial/inputs.json ]] && resume=(--resume)
  "$bin" sweep "$sweep" -q --jobs 2 "${slow[@]}" --out "$out" "${resume[@]}" || { echo "FAIL: resume $i"; fail=1; }
  same_as_ref "$out" "SIGKILL $i + --resume"
done
[[ $fail -eq 0 ]] && echo "sweep SIGKILL: every resumed sweep is byte-identical to the uninterrupted one"
exit $fail
