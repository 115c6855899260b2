#!/usr/bin/env bash
# Every shipped example, every paper base scenario and every good test input gives the same summary.json (less
# the ftcsim version block) and the same timeseries.csv as the release recorded in
# tests/data/regression/previous-release.sha256. The digests were recorded by the revision named in that file,
# before the step loop was rewritten, and recorded again only by a release meant to move a result: the one that
# added the pose error (a metric per statistic and a time-series column) and left a wheel told dead out of the peak
# and saturation figures. Its outputs were compared with the earlier release's first: they differed in exactly those
# keys and that column, and in one example's peak (circle_one_fault_pinv: front_left 22.32 -> 5.30 rad/s).
# Recorded again by the release that made the default encoder count 2048 per revolution and windowed the speed
# residual: the estimated-health examples moved; fault_profiles (65536 counts, a one-sample window) kept its time
# series byte for byte, and its summary changed only by the window's two keys, the count written as an integer
# and the resolved scenario's hash.
# Recorded again by the release that gave guidance: unicycle its alignment phase (controller.unicycle.k_psi): of the
# four scenarios under that guidance, the circle example and unicycle_lookahead_unused moved (RMS position error
# 0.01111 -> 0.01002 m and 0.00891 -> 0.00188 m); the set-point example and unicycle_never_engages kept their time
# series byte for byte, and their summaries changed only by the resolved scenario's hash (its new k_psi line).
# Usage: regression.sh BIN SRC [--record]   (--record rewrites the file from BIN; only for a release that is
# meant to move a result, and the commit says why)
set -uo pipefail
bin=$(realpath "$1")
src=$2
record=${3:-}
ref=tests/data/regression/previous-release.sha256
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src" || exit 1
# Relative paths: summary.json names the scenario file as given.
files=(scenarios/examples/*.yaml scenarios/paper/*_base.yaml tests/data/good/*.yaml)
: >"$work/now"
fail=0
for f in "${files[@]}"; do
  rel=$f
  d=$work/out/${rel//\//_}
  if ! "$bin" run "$f" -q --out "$d" --timeseries 2>/dev/null; then
    echo "FAIL $rel: exit code $?"; fail=1; continue
  fi
  # The version block names the build; everything after it is the result.
  s=$(sed '/^  "ftcsim": {/,/^  },/d' "$d/summary.json" | sha256sum | cut -c1-64)
  t=$(sha256sum <"$d/timeseries.csv" | cut -c1-64)
  echo "$s $t $rel" >>"$work/now"
done
if [[ $record == --record ]]; then
  { echo "# summary.json (less the version block) and timeseries.csv digests; recorded by $("$bin" --version 2>/dev/null | head -1)"
    cat "$work/now"; } >"$ref"
  echo "recorded $(wc -l <"$work/now") scenarios into $ref"
  exit $fail
fi
n=0
while read -r s t rel; do
  [[ $s == "#" ]] && continue
  now=$(grep " $rel\$" "$work/now" || true)
  if [[ -z $now ]]; then echo "FAIL $rel: not run"; fail=1; continue; fi
  read -r s2 t2 _ <<<"$now"
  if [[ $s != "$s2" ]]; then echo "FAIL $rel: summary.json differs from the previous release"; fail=1; fi
  if [[ $t != "$t2" ]]; then echo "FAIL $rel: timeseries.csv differs from the previous release"; fail=1; fi
  n=$((n + 1))
done <"$ref"
echo "$n scenarios compared with the previous release"
((n > 0)) || fail=1
exit $fail
