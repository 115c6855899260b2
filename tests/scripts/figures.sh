#!/usr/bin/env bash
# The figure command on a short run: every expected file exists and is a valid PNG / SVG of non-trivial size.
# Exit 77 (ctest: skipped) where gnuplot is not installed.
set -euo pipefail
bin=$1
src=$2
if ! command -v gnuplot >/dev/null; then
  echo "skip: gnuplot is not installed (Debian package gnuplot-nox; scripts/install-deps.sh adds it)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" run "$src/scenarios/examples/circle_one_fault_pinv.yaml" -q --timeseries --set simulation.dt=0.01 --out "$work/run"
bash "$src/scripts/plot-figures.sh" "$work/run"
fail=0
for name in path errors wheel_speeds; do
  png=$work/run/figures/$name.png
  svg=$work/run/figures/$name.svg
  if [[ $(head -c 8 "$png" | od -An -tx1 | tr -d ' \n') != 89504e470d0a1a0a ]] || (($(stat -c %s "$png") < 20000)); then
    echo "FAIL $name.png: not a PNG of at least 20 kB"; fail=1
  fi
  if ! head -c 2000 "$svg" | grep -q '<svg' || ! tail -c 100 "$svg" | grep -q '</svg>' || (($(stat -c %s "$svg") < 20000)); then
    echo "FAIL $name.svg: not a complete SVG of at least 20 kB"; fail=1
  fi
done
[[ $fail -eq 0 ]] && echo "figures: path, errors, wheel_speeds written as valid PNG and SVG"
exit $fail
