#!/usr/bin/env bash
# Every file in tests/data/bad/ gives exit 2, exactly one line on stderr ("error: ..."), the expected fragment
# (its "# expect:" line, or NAME.expect), nothing on stdout, and no file written. Every file in
# tests/data/good/ validates and runs with exit 0 (and its "# warn:" fragment, if any, as a warning).
set -uo pipefail
bin=$1
data=$2
work=$(mktemp -d)
trap 'chmod -R u+rwx "$work"; rm -rf "$work"' EXIT
fail=0
pass=0

expect_bad() {  # FILE FRAGMENT [ARGS...]
  local f=$1 frag=$2
  shift 2
  for cmd in validate run; do
    local out=$work/out.$cmd
    rm -rf "$out"
    mkdir -p "$out"
    local args=("$cmd" "$f" "$@")
    [[ $cmd == run ]] && args+=(--out "$out/o")
    "$bin" "${args[@]}" >"$work/stdout" 2>"$work/stderr"
    local rc=$?
    local lines
    lines=$(wc -l <"$work/stderr")
    if [[ $rc -ne 2 || $lines -ne 1 || -s $work/stdout ]] || ! grep -q '^error: ' "$work/stderr" ||
      ! grep -qF -- "$frag" "$work/stderr" || [[ -e $out/o ]]; then
      echo "FAIL $cmd $(basename "$f"): rc=$rc, $lines stderr line(s), want fragment: $frag"
      sed 's/^/    stderr: /' "$work/stderr" | head -3
      fail=$((fail + 1))
    else
      pass=$((pass + 1))
    fi
  done
}

for f in "$data"/bad/*.yaml; do
  if [[ -f $f.expect ]]; then
    frag=$(cat "$f.expect")
  else
    frag=$(sed -n '1s/^# expect: //p' "$f")
  fi
  [[ -n $frag ]] || { echo "FAIL $(basename "$f"): no '# expect:' line"; fail=$((fail + 1)); continue; }
  expect_bad "$f" "$frag"
done

# Inputs that cannot live in the repository as files.
expect_bad "$work/missing.yaml" "missing.yaml: cannot open file (got no such file"
mkdir -p "$work/a_directory.yaml"
expect_bad "$work/a_directory.yaml" "a_directory.yaml: is a directory"
# A device or FIFO as the CSV reference or the sweep base: refused, not read forever (/dev/zero grew to 3.9 GB)
# or waited on (a FIFO without a writer blocks).
printf 'trajectory: {type: csv, file: /dev/zero}\nsimulation: {duration: 1, dt: 0.01}\n' >"$work/csv_device.yaml"
expect_bad "$work/csv_device.yaml" "/dev/zero: is not a regular file (got a FIFO, socket or device; expected a CSV file)"
mkfifo "$work/ref.fifo"
printf 'trajectory: {type: csv, file: ref.fifo}\nsimulation: {duration: 1, dt: 0.01}\n' >"$work/csv_fifo.yaml"
expect_bad "$work/csv_fifo.yaml" "ref.fifo: is not a regular file"
printf 'base: ref.fifo\ngrid:\n  controller.gain: [1, 2]\n' >"$work/fifo_base.yaml"
timeout 20 "$bin" sweep "$work/fifo_base.yaml" -q --out "$work/fifo_sweep" 2>"$work/stderr"
rc=$?
if [[ $rc -ne 2 || -e $work/fifo_sweep ]] || ! grep -qF "base: cannot use the base scenario (got ref.fifo; expected a readable scenario: $work/ref.fifo: is not a regular file" "$work/stderr"; then
  echo "FAIL sweep with a FIFO as its base: rc=$rc"; sed 's/^/    stderr: /' "$work/stderr" | head -3; fail=$((fail + 1))
else
  pass=$((pass + 1))
fi
# The largest CSV reference (20,000 rows of 7 columns, every number at its longest): its resolved scenario,
# which holds every row, runs again. One row more is refused.
awk 'BEGIN { print "t,x,y,psi,x_dot,y_dot,psi_dot"; for (i = 0; i < 20000; i++)
  printf "%d.000000000000001,-1.2345678901234567e-100,-1.2345678901234567e-100,-1.2345678901234567e-100,-1.2345678901234567e-100,-1.2345678901234567e-100,-1.2345678901234567e-100\n", i }' >"$work/big.csv"
printf 'trajectory: {type: csv, file: big.csv}\nsimulation: {duration: 1, dt: 0.01}\n' >"$work/big.yaml"
if "$bin" validate "$work/big.yaml" --print-resolved >"$work/big_resolved.yaml" 2>"$work/stderr" &&
  "$bin" run "$work/big_resolved.yaml" -q 2>>"$work/stderr"; then
  pass=$((pass + 1))
else
  echo "FAIL the resolved scenario of a 20,000-row reference does not run"; sed 's/^/    stderr: /' "$work/stderr" | head -3
  fail=$((fail + 1))
fi
echo "20000.000000000000001,0,0,0,0,0,0" >>"$work/big.csv"
expect_bad "$work/big.yaml" "big.csv:20002:1: too many rows (got more than 20000; expected at most 20000 rows)"
head -c $((4 * 1024 * 1024 + 1)) /dev/zero | tr '\0' '#' >"$work/huge.yaml"
expect_bad "$work/huge.yaml" "huge.yaml: file too large (got 4194305 bytes; expected at most 4194304 bytes)"
if [[ $(id -u) -ne 0 ]]; then  # root reads mode-000 files anyway
  cp "$data/good/unicode_name.yaml" "$work/locked.yaml"
  chmod 000 "$work/locked.yaml"
  expect_bad "$work/locked.yaml" "locked.yaml: cannot read file"
else
  echo "skip: unreadable-file case (running as root, which can read mode-000 files)"
fi
expect_bad "$data/good/unicode_name.yaml" "--set controller.gain=[1, 2]:1:1: controller.gain: wrong type or length" \
  --set "controller.gain=[1, 2]"
expect_bad "$data/good/unicode_name.yaml" "--set faults=[{wheel: 9}]:1:10: faults.0.wheel: no such wheel" \
  --set "faults=[{wheel: 9}]"
# A key of 60,001 parts (one argument holds at most 128 KiB): refused at once; building its path was
# quadratic (400,000 parts took 65 s).
deep=$(python3 -c "print('.'.join(['a'] * 60001) + '=1')")
expect_bad "$data/good/unicode_name.yaml" "key too deep (got 60001 parts; expected at most 64)" --set "$deep"

for f in "$data"/good/*.yaml; do
  warn=$(sed -n '1s/^# warn: //p' "$f")
  "$bin" run "$f" -q --out "$work/good" >"$work/stdout" 2>"$work/stderr"
  rc=$?
  if [[ $rc -ne 0 ]] || { [[ -n $warn ]] && ! grep -qF -- "warning: " "$work/stderr"; } ||
    { [[ -n $warn ]] && ! grep -qF -- "$warn" "$work/stderr"; } || { [[ -z $warn ]] && [[ -s $work/stderr ]]; }; then
    echo "FAIL good $(basename "$f"): rc=$rc"
    sed 's/^/    stderr: /' "$work/stderr" | head -3
    fail=$((fail + 1))
  else
    pass=$((pass + 1))
  fi
done
echo "bad/good inputs: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
