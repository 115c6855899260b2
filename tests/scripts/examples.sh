#!/usr/bin/env bash
# Every shipped example scenario validates and runs with exit 0, without warnings, and writes its outputs.
set -uo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
for f in "$src"/scenarios/examples/*.yaml; do
  n=$(basename "$f" .yaml)
  if ! "$bin" run "$f" -q --out "$work/$n" 2>"$work/$n.err" || [[ -s $work/$n.err ]] || [[ ! -s $work/$n/summary.json ]]; then
    echo "FAIL $n:"; sed 's/^/    /' "$work/$n.err"; fail=1
  else
    echo "ok $n"
  fi
done
exit $fail
