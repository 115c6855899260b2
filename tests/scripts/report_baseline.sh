#!/usr/bin/env bash
# The report's ratio table against a baseline (--baseline allocation=pinv): every cell equals a hand computation
# from runs.csv (pairs of cases with the same fault set and speed limit, the median of rms_pose_m / the pinv
# case's, and the pairs won and lost), and bad --baseline values are refused with a message naming them. The
# worst-case list of a seeded sweep has one row per configuration and labels that show what varies, and the heat
# maps' layout follows what varies (the swept limit a facet, not pooled) or --rows/--cols/--facet.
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
  trajectory: {type: circle, radius: 2.0, speed: 0.2}
  initial_pose: [2.1, -0.1, 0.1]
  simulation: {dt: 0.01, duration: 30}
grid:
  faults: {wheels: [none, single, double], health: [0.0], onset: [10.0]}
  controller.allocation: [pinv, weighted_pinv, wls]
  robot.max_wheel_speed: [20, 8]
YAML
"$bin" sweep "$work/s.yaml" -q --out "$work/o" || { echo "FAIL: sweep"; exit 1; }
report "$work/o" --baseline allocation=pinv >/dev/null || { echo "FAIL: report"; exit 1; }
/usr/bin/python3 - "$work/o" <<'PY'
import csv, statistics, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/runs.csv", encoding="utf-8")))
fs = lambda r: r["failed_wheel_names"].replace(";", "+") or "none"
base = {(fs(r), r["robot.max_wheel_speed"]): float(r["rms_pose_m"]) for r in rows if r["allocation"] == "pinv"}
want = {}
for r in rows:
    if r["allocation"] == "pinv":
        continue
    want.setdefault((fs(r), r["allocation"]), []).append(float(r["rms_pose_m"]) / base[(fs(r), r["robot.max_wheel_speed"])])
md = open(f"{d}/report/report.md", encoding="utf-8").read().split("## Against allocation pinv", 1)[1].split("\n## ", 1)[0]
lines = [l for l in md.splitlines() if l.startswith("| ") and not l.startswith("| fault set") and "---" not in l]
head = [l for l in md.splitlines() if l.startswith("| fault set")][0].strip("| ").split(" | ")
methods = [h.split(" ", 1)[1] for h in head[1:]]
bad, n = 0, 0
for l in lines:
    cells = l.strip("| ").split(" | ")
    for m, c in zip(methods, cells[1:]):
        rs = want[(cells[0], m)]
        med = statistics.median(rs)
        expect = f"{med:.3g} {'better' if med < 1 else 'worse' if med > 1 else 'equal'} " \
                 f"(won {sum(x < 1 for x in rs)}, lost {sum(x > 1 for x in rs)} of {len(rs)})"
        n += 1
        if c != expect:
            bad += 1
            print(f"  {cells[0]} {m}: report '{c}', hand '{expect}'")
ok = bad == 0 and n == 11 * 2 and len(lines) == 11
print(("ok" if ok else "FAIL") + f": the baseline table's {n} cells equal the hand computation from runs.csv ({bad} differ)")
# The swept limit is pooled in this table, and the report says so.
print(("ok" if "Pooled over robot.max_wheel_speed. " in md else "FAIL") + ": the table names what it pools")
sys.exit(0 if ok and "Pooled over robot.max_wheel_speed. " in md else 1)
PY
[[ $? -eq 0 ]] || fail=1
# Worst cases over a seeded sweep: one row per configuration (its seeds pooled, with their range), labels that
# lead with the fault set and keep the swept limit's value.
cat >"$work/mc.yaml" <<'YAML'
base:
  trajectory: {type: circle, radius: 2.0, speed: 0.2}
  initial_pose: [2.1, -0.1, 0.1]
  sensors: {encoders: {noise: 0.05}}
  controller: {health: estimated}
  simulation: {dt: 0.002, duration: 15}
grid:
  faults: {wheels: [single, double], health: [0.0], onset: [5.0]}
  controller.allocation: [pinv, weighted_pinv]
  robot.max_wheel_speed: [20, 8]
  seed: {count: 3, first: 1}
YAML
"$bin" sweep "$work/mc.yaml" -q --out "$work/mc" || { echo "FAIL: seeded sweep"; exit 1; }
report "$work/mc" >/dev/null || { echo "FAIL: seeded report"; exit 1; }
/usr/bin/python3 - "$work/mc" <<'PY' || fail=1
import html, json, re, sys
# The labels as report.html's chart draws them, and each of them whole in report.md's SVG.
page = open(f"{sys.argv[1]}/report/report.html", encoding="utf-8").read()
chart_list = json.loads(re.search(r"window\.CHARTS = (\[.*?\]);</script>", page, re.S).group(1))
bars = [c for c in chart_list if "largest" in c["layout"]["title"]["text"]]
labels = [html.unescape(y) for y in bars[0]["data"][0]["y"]] if len(bars) == 1 else []
svg = open(f"{sys.argv[1]}/report/figures/worst_cases.svg", encoding="utf-8").read()
in_svg = all(html.escape(l, quote=False) in svg for l in labels)
print(("ok" if in_svg and labels else "FAIL") + ": the SVG twin shows the same labels whole")
heads = [l.split(" · 3 seeds")[0] for l in labels]
ok = in_svg and len(labels) == 15 and len(set(heads)) == 15 and all("3 seeds" in l and "…" not in l for l in labels) \
    and all(re.search(r"max_wheel_speed (20|8) ", l) for l in labels) and all(l.split(" · ")[0].replace("+", "").replace("_", "").isalpha() for l in labels)
print(("ok" if ok else "FAIL") + ": 15 distinct configurations, 3 seeds each, labels uncut, fault set first, the limit shown")
if not ok:
    print("\n".join("  " + l for l in labels))
sys.exit(0 if ok else 1)
PY
# The heat maps' layout: by default the fault set on rows, the allocation (the first varying column) on columns,
# one map per swept limit (a facet, not pooled), the seed pooled after saying what it changes; and as asked.
/usr/bin/python3 - "$work/mc/report/report.md" <<'PY' || fail=1
import sys
md = open(sys.argv[1], encoding="utf-8").read()
maps = [l for l in md.splitlines() if l.startswith("![Median RMS pose error")]
ok = maps == ["![Median RMS pose error, robot.max_wheel_speed 8: rows fault set, columns allocation](figures/heatmap_01.svg)",
              "![Median RMS pose error, robot.max_wheel_speed 20: rows fault set, columns allocation](figures/heatmap_02.svg)"]
ok = ok and "| map | fault set | allocation pinv | allocation weighted_pinv |" in md
ok = ok and "pooled over simulation.seed" in md and "over the seeds of one configuration rms_pose_m varies by up to" in md
print(("ok" if ok else "FAIL") + ": the limit is a facet (two maps), the columns are the allocations, the seed is pooled with its effect stated")
sys.exit(0 if ok else 1)
PY
report "$work/mc" --rows failed_wheel_names --cols robot.max_wheel_speed --facet allocation --force >/dev/null || fail=1
check "--cols and --facet choose the layout" \
  "grep -q 'Median RMS pose error, allocation pinv: rows fault set, columns robot.max_wheel_speed' '$work/mc/report/report.md' && grep -q '| map | fault set | robot.max_wheel_speed 8 | robot.max_wheel_speed 20 |' '$work/mc/report/report.md'"
report "$work/mc" --facet none --force >/dev/null || fail=1
check "--facet none draws one map, pooling the limit" \
  "[[ \$(grep -c '^!\[Median RMS pose error' '$work/mc/report/report.md') -eq 1 ]] && grep -q 'pooled over robot.max_wheel_speed, simulation.seed' '$work/mc/report/report.md'"
report "$work/mc" --cols speed --force >/dev/null 2>"$work/err"; rc=$?
check "an unknown --cols column is refused (rc $rc)" "[[ $rc -eq 2 ]] && grep -q -- '--cols speed: not a column that describes the cases' '$work/err'"
report "$work/o" --baseline allocation=cgi --force >/dev/null 2>"$work/err"; rc=$?
check "a value no case has is refused, with the values (rc $rc)" \
  "[[ $rc -eq 2 ]] && grep -q 'no case has allocation cgi; its values are pinv, weighted_pinv, wls' '$work/err'"
report "$work/o" --baseline method=pinv --force >/dev/null 2>"$work/err"; rc=$?
check "a column that does not describe the cases is refused (rc $rc)" \
  "[[ $rc -eq 2 ]] && grep -q 'method is not a column that describes the cases; expected one of' '$work/err'"
report "$work/o" --baseline pinv --force >/dev/null 2>"$work/err"; rc=$?
check "a baseline without = is refused (rc $rc)" "[[ $rc -eq 2 ]] && grep -q 'expected COLUMN=VALUE' '$work/err'"
"$bin" run "$src/scenarios/examples/circle_no_fault.yaml" -q --out "$work/run" || fail=1
report "$work/run" --baseline allocation=pinv >/dev/null 2>"$work/err"; rc=$?
check "a single run has no baseline table (rc $rc)" "[[ $rc -eq 2 ]] && grep -q 'applies to a sweep' '$work/err'"
exit $fail
