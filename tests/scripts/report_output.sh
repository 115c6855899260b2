#!/usr/bin/env bash
# The report's output directory follows ftcsim's rules (docs/robustness.md "Output directories"): a directory of
# user files is refused and left as it was, --force replaces only the report's names, a link planted at a
# temporary's name is never followed, figure files are named by index (labels can be anything), and labels
# reach report.md escaped.
set -uo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
report() { /usr/bin/python3 "$src/scripts/report/report.py" "$@" --bin "$bin"; }

cat >"$work/s.yaml" <<'YAML'
base:
  trajectory: {type: circle, radius: 1.0, speed: 0.2}
  simulation: {dt: 0.01, duration: 2}
grid:
  name: ["a b", "ab", "<script>alert(1)</script>", "<img src=x onerror=alert(1)>"]
YAML
"$bin" sweep "$work/s.yaml" -q --out "$work/o" || { echo "FAIL: sweep"; exit 1; }

# User files, among them the report's own names.
u=$work/u
mkdir -p "$u/figures" && echo mine >"$u/figures/keep.txt" && echo mine >"$u/report.md" && echo mine >"$u/notes.txt"
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }
before=$(snapshot "$u")
report "$work/o" --out "$u" >/dev/null 2>"$work/err"; rc=$?
check "a directory of user files is refused (rc $rc)" "[[ $rc -eq 2 ]] && grep -q 'has no ftcsim marker' '$work/err'"
check "and left as it was" "[[ \"\$(snapshot '$u')\" == \"\$before\" ]] && [[ ! -e '$u/.ftcsim' ]]"
report "$work/o" --out "$u" --force >/dev/null 2>"$work/err"; rc=$?
check "--force still refuses a user's file inside figures/ (rc $rc)" \
  "[[ $rc -eq 2 ]] && grep -q 'figures/keep.txt: not a file ftcsim wrote' '$work/err' && [[ \"\$(snapshot '$u')\" == \"\$before\" ]]"
rm "$u/figures/keep.txt"
report "$work/o" --out "$u" --force >/dev/null 2>"$work/err"; rc=$?
check "--force replaces only the report's names (rc $rc)" \
  "[[ $rc -eq 0 ]] && grep -q 'replaced $u/report.md, which ftcsim had not written' '$work/err' && [[ \$(cat '$u/notes.txt') == mine ]]"

# A link planted at the temporary's old fixed name in a report directory.
report "$work/o" >/dev/null || { echo "FAIL: report"; exit 1; }
echo precious >"$work/precious.txt"
for f in report.html report.md; do ln -s "$work/precious.txt" "$work/o/report/$f.tmp"; done
report "$work/o" >/dev/null 2>&1; rc=$?
check "a planted link is never written through (rc $rc)" "[[ $rc -eq 0 && \$(cat '$work/precious.txt') == precious ]]"

# Labels: four names as facets give four heat maps (not two files for 'a b' and 'ab'), and report.md shows them
# as text. (By default the one varying column is the maps' columns: one map.)
report "$work/o" --facet name >/dev/null || { echo "FAIL: report --facet name"; exit 1; }
check "figure files are named by index" "[[ \$(ls '$work/o/report/figures' | grep -c '^heatmap_0[1-4].svg\$') -eq 4 ]]"
check "report.md carries no raw <script> or <img" \
  "! grep -q '<script>\|<img' '$work/o/report/report.md' && grep -q '&lt;script&gt;alert(1)&lt;/script&gt;' '$work/o/report/report.md'"
# The report draws only files that belong to the row or run they are labelled with.
"$bin" sweep "$work/s.yaml" -q --per-run --timeseries --out "$work/p" || { echo "FAIL: sweep --per-run"; exit 1; }
cp -r "$work/p" "$work/p_clean" && rm -rf "$work/p_clean/cases" "$work/p_clean/report"
# No per-case files: the report re-runs the worst case from the sweep file; that is the reference.
python3 - "$work/p_clean/.ftcsim" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["files"].remove("cases"); json.dump(m, open(sys.argv[1], "w"))
PY
report "$work/p_clean" >/dev/null || { echo "FAIL: report without cases/"; exit 1; }
for c in "$work"/p/cases/*/; do
  echo "# edited" >>"$c/scenario.resolved.yaml"
  printf 't_s,x_m\n0,1e9\n' >"$c/timeseries.csv"
done
report "$work/p" >/dev/null 2>"$work/err"; rc=$?
check "case directories whose hash is not the row's are not drawn (rc $rc)" \
  "[[ $rc -eq 0 ]] && cmp -s '$work/p/report/figures/worst_case_path.svg' '$work/p_clean/report/figures/worst_case_path.svg'"
"$bin" run "$src/scenarios/examples/circle_no_fault.yaml" --set simulation.duration=2 -q --timeseries --out "$work/r" || exit 1
python3 - "$work/r/.ftcsim" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["files"].remove("timeseries.csv"); json.dump(m, open(sys.argv[1], "w"))
PY
report "$work/r" >/dev/null
check "a run's timeseries.csv that its marker does not list is not drawn" \
  "grep -q 'timeseries.csv is not drawn' '$work/r/report/report.html' && ! grep -q '<figure>' '$work/r/report/report.html'"
exit $fail
