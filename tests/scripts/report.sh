#!/usr/bin/env bash
# The report opens in headless Chromium: every chart and heat map drawn, the case table filled, no script error, a
# screenshot that is not blank (and a blank page judged blank), no network needed; the page's self-test
# (#selftest) drives its controls and checks its heat maps against report.py's medians; the same inputs give the
# same bytes; an unfinished sweep is refused. Skips (77) when Chromium is not installed (install-deps.sh --test).
set -uo pipefail
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
browser=$(command -v chromium || command -v chromium-browser || true)
[[ -n $browser ]] || { echo "skip: chromium not installed (scripts/install-deps.sh --test installs it)"; exit 77; }
# No network: a proxy nobody listens on.
# The virtual time budget lets the charts' promises settle before the DOM is read.
chrome() { timeout 120 "$browser" --headless=new --no-sandbox --disable-gpu --hide-scrollbars --proxy-server=127.0.0.1:9 \
  --user-data-dir="$work/profile" --virtual-time-budget=30000 "$@" 2>>"$work/chromium.err"; }

"$bin" sweep "$src/scenarios/sweeps/two_fault_saturation.yaml" --set simulation.dt=0.01 --per-run -q --out "$work/sweep" ||
  { echo "FAIL: sweep"; exit 1; }
/usr/bin/python3 "$src/scripts/report/report.py" "$work/sweep" --bin "$bin" >/dev/null || { echo "FAIL: report"; exit 1; }
html=$work/sweep/report/report.html
cp -r "$work/sweep/report" "$work/first"
/usr/bin/python3 "$src/scripts/report/report.py" "$work/sweep" --bin "$bin" >/dev/null
check "the same inputs give the same bytes" "diff -r '$work/first' '$work/sweep/report' >/dev/null"
# Outside plotly.js, which is embedded as Debian ships it (its comments cite web pages); it loads nothing itself.
/usr/bin/python3 -c 'import re, sys; t = open(sys.argv[1]).read(); print(re.sub(r"<script>/\*\*\n\* plotly\.js v.*?</script>", "", t, flags=re.S))' \
  "$html" >"$work/page_without_plotly.html"
check "the page references nothing on the network" \
  "! grep -Eo '(src|href)=[\"'\''][a-z]+://' '$work/page_without_plotly.html' | grep -q . && [[ \$(wc -c <'$work/page_without_plotly.html') -lt 3000000 ]]"
figures=$(grep -o '<figure>' "$html" | wc -l)
maps=$(ls "$work/sweep/report/figures" | grep -c '^heatmap_')
check "the page has charts ($figures) and the default layout $maps heat maps" "[[ $figures -ge 10 && $maps -eq 2 ]]"
check "the Markdown twin links every chart and map" "[[ \$(grep -c '](figures/' '$work/sweep/report/report.md') -eq $((figures + maps)) ]]"
check "the page embeds plotly.js" "grep -q 'plotly.js v2' '$html'"

chrome --dump-dom "file://$html" >"$work/dom.html"
body=$(grep -o '<body[^>]*>' "$work/dom.html" | head -1)
echo "    $body"
check "the script ran to the end" "[[ '$body' == *'data-rendered=\"yes\"'* ]]"
check "no script error" "[[ '$body' == *'data-errors=\"0\"'* ]]"
all=$((figures + maps))
check "every chart and map is drawn with a size ($all/$all)" "[[ '$body' == *'data-figures=\"$all/$all\"'* ]]"
check "the tables have rows" "[[ '$body' =~ data-table-rows=\\\"([0-9]+)\\\" ]] && (( BASH_REMATCH[1] >= 48 ))"
check "no console error" "! grep -qi 'uncaught' '$work/chromium.err'"
# The self-test: the maps of the default layout have report.py's medians, and the metric, rows and facet controls
# each change what is drawn.
chrome --dump-dom "file://$html#selftest" >"$work/dom_test.html"
tbody=$(grep -o '<body[^>]*>' "$work/dom_test.html" | head -1)
echo "    $tbody" | grep -o 'data-selftest="[^"]*"'
check "the page's self-test passes" "[[ '$tbody' == *'data-selftest=\"pass: '* && '$tbody' == *'data-errors=\"0\"'* ]]"

chrome --screenshot="$work/shot.png" --window-size=1250,2600 "file://$html" >/dev/null
read -r w h frac colours < <(python3 "$src/tests/scripts/png_stats.py" "$work/shot.png")
echo "    screenshot ${w}x${h}: non-white fraction $frac, $colours colours"
check "the screenshot is not blank" "python3 -c 'import sys; sys.exit(not ($frac > 0.05 and $colours > 50))'"
echo '<!DOCTYPE html><html><body></body></html>' >"$work/blank.html"
chrome --screenshot="$work/blank.png" --window-size=1250,2600 "file://$work/blank.html" >/dev/null
read -r _ _ bfrac bcolours < <(python3 "$src/tests/scripts/png_stats.py" "$work/blank.png")
check "a blank page is judged blank ($bfrac, $bcolours colours)" "python3 -c 'import sys; sys.exit(not ($bfrac < 0.001))'"

# Without --per-run the worst and best cases are re-run from `ftcsim sweep --print-case`, checked by their hash.
(cd "$src" && "$bin" sweep scenarios/sweeps/two_fault_saturation.yaml --set simulation.dt=0.01 -q --out "$work/plain")
(cd "$src" && /usr/bin/python3 scripts/report/report.py "$work/plain" --bin "$bin" >/dev/null)
plain_figures=$(grep -o '<figure>' "$work/plain/report/report.html" | wc -l)
check "a sweep without --per-run gets the same $figures figures ($plain_figures)" "[[ $plain_figures -eq $figures ]]"
check "and the same per-case figures" "cmp -s '$work/plain/report/figures/worst_case_path.svg' '$work/sweep/report/figures/worst_case_path.svg'"
sed -i 's/"simulation.dt=0.01"/"simulation.dt=0.02"/' "$work/plain/sweep.json"
(cd "$src" && /usr/bin/python3 scripts/report/report.py "$work/plain" --bin "$bin" >/dev/null)
check "a sweep file that no longer gives the case's hash is named, not drawn" \
  "grep -q 'no longer has the scenario hash' '$work/plain/report/report.html'"

# A run directory with a time series.
"$bin" run "$src/scenarios/examples/square_waypoints.yaml" --set simulation.dt=0.01 -q --timeseries --every 5 --out "$work/run"
/usr/bin/python3 "$src/scripts/report/report.py" "$work/run" >/dev/null
chrome --dump-dom "file://$work/run/report/report.html" >"$work/dom_run.html"
rbody=$(grep -o '<body[^>]*>' "$work/dom_run.html" | head -1)
check "a run report renders its 5 figures" "[[ '$rbody' == *'data-figures=\"5/5\"'* && '$rbody' == *'data-errors=\"0\"'* ]]"
# A dynamic-plant run: the torque and slip figures and the plant's table as well.
"$bin" run "$src/scenarios/examples/dynamic_circle.yaml" --set simulation.duration=30 -q --timeseries --every 10 --out "$work/dyn"
/usr/bin/python3 "$src/scripts/report/report.py" "$work/dyn" >/dev/null
chrome --dump-dom "file://$work/dyn/report/report.html" >"$work/dom_dyn.html"
dbody=$(grep -o '<body[^>]*>' "$work/dom_dyn.html" | head -1)
check "a dynamic run report renders its 7 figures" "[[ '$dbody' == *'data-figures=\"7/7\"'* && '$dbody' == *'data-errors=\"0\"'* ]]"
check "and the plant's table" "grep -q 'peak torque \\[N m\\]' '$work/dyn/report/report.html' && [[ -s '$work/dyn/report/figures/run_torque.svg' && -s '$work/dyn/report/figures/run_slip.svg' ]]"

# Refusals: exit 2 and one line.
mkdir -p "$work/partial" && touch "$work/partial/runs.csv"
/usr/bin/python3 "$src/scripts/report/report.py" "$work/partial" 2>"$work/err"; rc=$?
check "an unfinished sweep is refused (rc $rc)" "[[ $rc -eq 2 ]] && grep -q 'has not finished' '$work/err'"
/usr/bin/python3 "$src/scripts/report/report.py" "$work/nothing" 2>"$work/err"; rc=$?
check "a directory that is not an output is refused (rc $rc)" "[[ $rc -eq 2 ]] && grep -q 'not an ftcsim output' '$work/err'"
exit $fail
