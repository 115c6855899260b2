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
report() { python3 "$src/scripts/report/report.py" "$@" --bin "$bin"; }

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

# Labels: four names give four heat maps (not two files for 'a b' and 'ab'), and report.md shows them as text.
check "figure files are named by index" "[[ \$(ls '$work/o/report/figures' | grep -c '^heatmap_0[1-4].svg\$') -eq 4 ]]"
check "report.md carries no raw <script> or <img" \
  "! grep -q '<script>\|<img' '$work/o/report/report.md' && grep -q '&lt;script&gt;alert(1)&lt;/script&gt;' '$work/o/report/report.md'"
exit $fail
