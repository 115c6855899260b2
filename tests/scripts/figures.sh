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
# The same inputs give the same bytes.
bash "$src/scripts/plot-figures.sh" "$work/run" "$work/again"
diff -r "$work/run/figures" "$work/again" >/dev/null || { echo "FAIL: a second drawing differs"; fail=1; }
# Several runs overlaid; a partial fault is labelled with its health; names are drawn as written.
"$bin" run "$src/scenarios/examples/square_waypoints.yaml" -q --timeseries --out "$work/sq1"
"$bin" run "$src/scenarios/examples/square_waypoints.yaml" -q --timeseries --set controller.allocation=pinv --out "$work/sq2"
bash "$src/scripts/plot-figures.sh" "$work/sq1" "$work/sq2" --out "$work/overlay"
for name in path errors wheel_speeds; do
  [[ -s $work/overlay/$name.png && -s $work/overlay/$name.svg ]] || { echo "FAIL: overlay $name missing"; fail=1; }
done
grep -q 'square_waypoints (sq2)' "$work/overlay/path.svg" || { echo "FAIL: the overlay does not name the second run"; fail=1; }
bash "$src/scripts/plot-figures.sh" "$work/sq1"
grep -q '(health 0.3)' "$work/sq1/figures/wheel_speeds.svg" || { echo "FAIL: wheel 3 at 30 % is not labelled (health 0.3)"; fail=1; }
grep -q '(failed)' "$work/sq1/figures/wheel_speeds.svg" && { echo "FAIL: a 30 % wheel is labelled (failed)"; fail=1; }
grep -q '>square_waypoints<' "$work/sq1/figures/errors.svg" || { echo "FAIL: an underscore was not drawn as written"; fail=1; }
# Legends, onsets, targets, delivered speeds and scales (docs/report.md, "Figures").
"$bin" run "$src/scenarios/examples/circle_one_fault_weighted.yaml" -q --timeseries --set simulation.dt=0.01 --out "$work/wpinv"
bash "$src/scripts/plot-figures.sh" "$work/run" "$work/wpinv" --out "$work/pair"
bash "$src/scripts/plot-figures.sh" "$work/wpinv"
"$bin" run "$src/scenarios/examples/setpoint_two_faults_los.yaml" -q --timeseries --set simulation.dt=0.01 --out "$work/sp"
bash "$src/scripts/plot-figures.sh" "$work/sp"
/usr/bin/python3 - "$work" "$src" <<'PY' || fail=1
import re, sys
work, src = sys.argv[1], sys.argv[2]
read = lambda p: open(p, encoding="utf-8").read()
titles = lambda svg: re.findall(r"<title>([^<]*)</title>|<text>([^<]*)</text>", svg)
fails = []
def check(ok, what):
    print(("ok" if ok else "FAIL") + ": " + what)
    ok or fails.append(what)
# Two runs that agree until the fault: their onsets fall on one point, drawn once with both names.
path = read(f"{work}/pair/path.svg")
check(path.count("fault onset (circle_one_fault_pinv, circle_one_fault_weighted)") == 1 and path.count("fault onset (") == 1,
      "coinciding onsets on the path are one marker naming both runs")
# Drawn once: the onset's point type (pt 7, gnuplot's gpPt6) appears in the legend and once on the path.
check(path.count("xlink:href='#gpPt6'") == 2, f"and that marker is drawn once ({path.count(chr(39) + '#gpPt6' + chr(39))} uses of it)")
errs = read(f"{work}/pair/errors.svg")
check(errs.count("fault onset 20 s") == 2 and "fault onset 20 s (" not in errs,
      "the error panels' onset, the same time in both runs, is one legend entry per panel, unlabelled by run")
# pinv commands the dead wheel: its delivered speed (0) is drawn beside the command; weighted_pinv delivers what
# it commands.
check("1 front left (failed) commanded" in read(f"{work}/run/figures/wheel_speeds.svg")
      and "1 front left (failed) delivered" in read(f"{work}/run/figures/wheel_speeds.svg"),
      "a dead wheel's delivered speed is drawn beside its command")
check("delivered" not in read(f"{work}/wpinv/figures/wheel_speeds.svg"), "a wheel that delivers its command has one line")
check("target (set point)" in read(f"{work}/sp/figures/path.svg"), "a set point is marked as the target")
check("fault onset" not in read(f"{work}/sp/figures/errors.svg"), "a run whose faults start at t = 0 has no onset marker")
# The wheel panels share one y-scale: the y tick labels of the two panels are the same, at the same heights.
def y_ticks(svg):
    by_x = {}
    for x, y, t in re.findall(r'translate\(([\d.]+),([\d.]+)\)"[^>]*text-anchor="end">\s*<text>(-?[\d.]+)</text>', svg):
        by_x.setdefault(round(float(x)), []).append((y, t))
    return list(by_x.values())
for f in (f"{src}/results/paper/figures/wheel_speeds_one_fault.svg", f"{work}/pair/wheel_speeds.svg"):
    panels = y_ticks(read(f))
    check(len(panels) >= 2 and all(p == panels[0] for p in panels) and len(panels[0]) >= 4,
          f"{f.rsplit('/', 2)[-2]}/{f.rsplit('/', 1)[-1]}: the wheel panels ({len(panels)} columns of them) share one y-scale")
# Legends below the panels: no key entry lies inside a plot area (its y below every panel's bottom axis).
svg = read(f"{src}/results/paper/figures/errors_one_fault.svg")
key_y = [float(y) for y, t in re.findall(r'translate\([\d.]+,([\d.]+)\)"[^>]*text-anchor="end">\s*<text>([^<]*[a-z][^<]*)</text>', svg)
         if t.startswith(("x_e", "y_e", "psi_e", "P_e", "fault onset"))]
ticks = [float(y) for p in y_ticks(svg) for y, _ in p]
check(key_y and min(key_y) > max(ticks) + 20, "the error panels' legends sit below the plots")
sys.exit(1 if fails else 0)
PY
# A straight path keeps a readable y axis, and a 30,000-row series is cut to at most 4 rows per pixel column.
python3 - "$src" "$work/sq1" <<'PY' || fail=1
import os, sys
sys.path.insert(0, os.path.join(sys.argv[1], "scripts", "plot"))
import figures, tempfile
figures.Series.tmp = tempfile.mkdtemp()
run = sys.argv[2]
s = figures.series(run)
cols = ["e_x_m", "e_y_m", "e_psi_rad", "e_pos_m"]
rows = sum(1 for _ in open(s.against_time(cols))) - 1
bound = 4 * figures.PLOT_WIDTH_PX * len(cols) + 2
ok = len(s.rows) == 30001 and rows <= bound
for c in cols:  # the envelope of every column is kept exactly
    full = s.values(c)
    dec = [float(r.split(",")[s.col[c]]) for r in open(s.against_time(cols)).read().splitlines()[1:]]
    ok = ok and min(dec) == min(full) and max(dec) == max(full)
print(f"decimation: {len(s.rows)} rows -> {rows} (bound {bound}); envelope kept: {ok}")
(x0, x1), (y0, y1) = figures.path_ranges([run])
# the shipped square is square; a line along x gets a y span of at least MIN_PATH_SPAN of its x span
s.rows = [[r[0]] + r[1:] for r in s.rows]
for k, r in enumerate(s.rows):
    for name in ("y_m", "y_d_m"):
        r[s.col[name]] = "0"
figures._series[run] = s
(lx0, lx1), (ly0, ly1) = figures.path_ranges([run])
line_ok = (ly1 - ly0) >= figures.MIN_PATH_SPAN * (lx1 - lx0) * 0.999
print(f"path ranges: square {x1 - x0:.3f} x {y1 - y0:.3f} m; a straight line {lx1 - lx0:.3f} x {ly1 - ly0:.3f} m: {line_ok}")
sys.exit(0 if ok and line_ok else 1)
PY
exit $fail
