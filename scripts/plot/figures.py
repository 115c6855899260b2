#!/usr/bin/env python3
"""Figures like the paper's, drawn by gnuplot (Debian's gnuplot-nox) from ftcsim time series. Stdlib only.

  figures.py paper RUNS_DIR OUT_DIR       the paper's figures from a reproduce-paper.sh runs directory
                                          (table12, table3, table4 sweeps run with --per-run --timeseries)
  figures.py run RUN_DIR... [--out DIR]   path, errors and wheel speeds of one or more
                                          `ftcsim run --timeseries --out RUN_DIR`, overlaid (default DIR:
                                          RUN_DIR/figures for one run, figures/ for several)

Every figure is written as PNG and SVG, the same bytes for the same inputs. Text is drawn as written
(noenhanced: an underscore is an underscore). Long series are decimated before plotting (decimate()), so that
the drawn line is within PIXEL_TOLERANCE of the full one. Legends sit outside the plots (below a panel, right of
a path), so they never cover data; health changes at one time are one marker, named in the legend; a set point
is marked as the target; a wheel whose delivered speed differs from its command gets both lines; the wheel-speed
panels of one figure share one y-scale.
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from ftcsim_out import DELIVERED_DIFFERS_rad_s, PAIRS, WHEELS, case_dir  # noqa: E402

PAIR_TITLE = {p: f"both {p.replace('_', ' ')} wheels active" for p in PAIRS}
PLOT_WIDTH_PX = 1200  # the plot area of a 1400-px figure, the finest it can show
PIXEL_TOLERANCE = 1.0  # [px] the largest distance between the decimated and the full line
MIN_PATH_SPAN = 0.25  # an axis of a path figure spans at least this fraction of the other (and 0.1 m)
ONSET_STYLE = "dt 2 lw 1.5 lc rgb 'gray30'"
COLORS = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]


def gq(text):
    """A gnuplot single-quoted string: a quote inside is doubled."""
    return "'" + str(text).replace("'", "''") + "'"


def gnuplot(script, out_base):
    """Runs `script` once per format; the script draws into the output set here. A failed run leaves no file."""
    if shutil.which("gnuplot") is None:
        sys.exit("error: gnuplot not found (Debian package gnuplot-nox; scripts/install-deps.sh installs it)")
    for term, ext in (("pngcairo size 1400,900 font 'DejaVu Sans,13' linewidth 1.5 noenhanced", "png"),
                      ("svg size 1400,900 font 'DejaVu Sans,13' linewidth 1.5 background rgb 'white' noenhanced", "svg")):
        tmp_out = f"{out_base}.{ext}.tmp"
        head = (f"set terminal {term}\nset output {gq(tmp_out)}\n"
                "set datafile separator ','\nset datafile columnheaders\nset grid\nset key box\n"
                "set autoscale xfix\n")
        with tempfile.NamedTemporaryFile("w", suffix=".gp", delete=False) as f:
            f.write(head + script + "\nunset output\n")
            path = f.name
        try:
            r = subprocess.run(["gnuplot", path], stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                sys.exit(f"error: gnuplot failed on {out_base}.{ext}: {r.stderr.strip()}")
            os.replace(tmp_out, f"{out_base}.{ext}")
        finally:
            os.unlink(path)
            if os.path.exists(tmp_out):
                os.unlink(tmp_out)


def onsets_of(run_dir):
    """Every health change of a run: its phases' start times after the first."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        return [p["t_begin_s"] for p in json.load(f)["phases"][1:]]


def onset_of(run_dir):
    """The first health change, or None."""
    return next(iter(onsets_of(run_dir)), None)


def fmt_t(t):
    return f"{t:g} s"


KEY_COLUMNS = 3  # entries per row of a legend below a panel
XLABEL_T = "set xlabel 't [s]' offset 0,0.3\n"


def key_below(entries):
    """A legend below each panel, in rows of KEY_COLUMNS, with a bottom margin that holds the tick labels, the
    x label and `entries` entries, the same for every panel of a figure so that the panels keep one height."""
    rows = -(-entries // KEY_COLUMNS)
    return (f"set key outside below horizontal maxcols {KEY_COLUMNS} font ',10'\n"
            f"set bmargin {3.5 + 1.2 * rows:.1f}\n")


def onset_marks(times, runs_of=None, runs=0):
    """Vertical lines at the health changes, each time once, and one legend entry naming them (plotted as NaN, so
    that the label sits in the legend and not over the data). runs_of[t], for overlays: the runs a time belongs to,
    named unless it is every one of the `runs`. Returns (set-commands, plot-clause or None)."""
    times = sorted(set(times))
    if not times:
        return "", None
    s = "".join(f"set arrow from {t!r}, graph 0 to {t!r}, graph 1 nohead {ONSET_STYLE}\n" for t in times)
    whose = lambda t: "" if not runs_of or len(runs_of[t]) == runs else " (" + ", ".join(runs_of[t]) + ")"
    name = ("fault onset " if len(times) == 1 else "health changes ") + ", ".join(fmt_t(t) + whose(t) for t in times)
    return s, f"NaN with lines {ONSET_STYLE} title {gq(name)}"


def final_health(run_dir):
    """Each wheel's health in the last phase."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        ph = json.load(f)["phases"]
    return dict(zip(WHEELS, ph[-1]["health"]))


def health_tag(h):
    return "" if h >= 1 else " (failed)" if h == 0 else f" (health {h:g})"


def run_label(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            name = json.load(f).get("scenario", {}).get("name", "")
    except (OSError, ValueError):
        name = ""
    return name or os.path.basename(os.path.abspath(run_dir))


class Series:
    """A run's timeseries.csv, and decimated copies of it for plotting (written into a temporary directory)."""

    tmp = None  # set by with_tmp()

    def __init__(self, run_dir):
        self.path = os.path.join(run_dir, "timeseries.csv")
        with open(self.path, newline="") as f:
            rows = list(csv.reader(f))
        self.header, self.rows = rows[0], rows[1:]
        self.col = {h: i for i, h in enumerate(self.header)}
        self.t = [float(r[0]) for r in self.rows]
        self.cache = {}

    def values(self, name):
        i = self.col[name]
        return [float(r[i]) for r in self.rows]

    def _write(self, tag, keep):
        out = os.path.join(Series.tmp, f"{len(os.listdir(Series.tmp)):04d}_{tag}.csv")
        with open(out, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(self.header)
            for k in sorted(keep):
                w.writerow(self.rows[k])
        return out

    def _always(self, onset):
        keep = {0, len(self.rows) - 1}
        if onset is not None:
            keep.update(k for k, t in enumerate(self.t) if abs(t - onset) < 1e-9)
        return keep

    def against_time(self, columns, onset=None):
        """Rows such that every column, drawn against t, is within PIXEL_TOLERANCE: per pixel column of the
        plot, its first, last, lowest and highest row."""
        key = ("t", tuple(columns), onset)
        if key not in self.cache:
            keep = self._always(onset)
            t0, t1 = self.t[0], self.t[-1]
            per_px = (t1 - t0) / (PLOT_WIDTH_PX / PIXEL_TOLERANCE) if t1 > t0 else 1.0
            for name in columns:
                y = self.values(name)
                start = 0
                while start < len(y):
                    px = int((self.t[start] - t0) / per_px)
                    end, lo, hi = start, start, start
                    while end + 1 < len(y) and int((self.t[end + 1] - t0) / per_px) == px:
                        end += 1
                        lo = end if y[end] < y[lo] else lo
                        hi = end if y[end] > y[hi] else hi
                    keep.update((start, lo, hi, end))
                    start = end + 1
            self.cache[key] = self._write("t", keep)
        return self.cache[key]

    def path_xy(self, pairs, units_per_px, onset=None):
        """Rows such that each (x, y) line is within PIXEL_TOLERANCE: a row is kept once it is a pixel away
        from the last kept one on any of the lines."""
        key = ("xy", tuple(pairs), units_per_px, onset)
        if key not in self.cache:
            keep = self._always(onset)
            step = PIXEL_TOLERANCE * units_per_px
            cols = [(self.values(x), self.values(y)) for x, y in pairs]
            last = [(xs[0], ys[0]) for xs, ys in cols]
            for k in range(1, len(self.rows)):
                if any(max(abs(xs[k] - lx), abs(ys[k] - ly)) >= step for (xs, ys), (lx, ly) in zip(cols, last)):
                    keep.add(k)
                    keep.add(k - 1)  # the turn before the jump, so a corner stays a corner
                    last = [(xs[k], ys[k]) for xs, ys in cols]
            self.cache[key] = self._write("xy", keep)
        return self.cache[key]


def ts(run_dir):
    return os.path.join(run_dir, "timeseries.csv")


_series = {}


def series(run_dir):
    if run_dir not in _series:
        _series[run_dir] = Series(run_dir)
    return _series[run_dir]


def path_ranges(runs):
    """x and y ranges of the paths, padded, with neither axis spanning less than MIN_PATH_SPAN of the other."""
    xs = [v for r in runs for c in ("x_m", "x_d_m") for v in series(r).values(c)]
    ys = [v for r in runs for c in ("y_m", "y_d_m") for v in series(r).values(c)]
    (x0, x1), (y0, y1) = (min(xs), max(xs)), (min(ys), max(ys))
    span = max(x1 - x0, y1 - y0, 0.1 / MIN_PATH_SPAN)
    out = []
    for lo, hi in ((x0, x1), (y0, y1)):
        half = max(hi - lo, MIN_PATH_SPAN * span) / 2 * 1.06
        mid = (lo + hi) / 2
        out.append((mid - half, mid + half))
    return out


def path_figure(runs, labels, out_base, title):
    """Desired and actual x-y paths, start and fault onset marked (Fig. S5), a set point marked as the target;
    several runs overlaid. Onsets that fall on one point (the runs agree until then) are one marker."""
    t0 = onset_of(runs[0])
    (x0, x1), (y0, y1) = path_ranges(runs)
    per_px = max(x1 - x0, y1 - y0) / (PLOT_WIDTH_PX * 0.6)  # the plot is about 0.6 of the width with the key outside
    first = series(runs[0]).path_xy([("x_d_m", "y_d_m"), ("x_m", "y_m")], per_px, t0)
    ref = (series(runs[0]).values("x_d_m"), series(runs[0]).values("y_d_m"))
    fixed = len(set(zip(*ref))) == 1  # a set point: a line of one point would not show
    plots = [f"{gq(first)} every ::0::0 using 'x_d_m':'y_d_m' with points pt 3 ps 4 lw 2 lc rgb 'black' "
             f"title 'target (set point)'" if fixed else
             f"{gq(first)} using 'x_d_m':'y_d_m' with lines lw 2 lc rgb 'black' title 'desired'"]
    marks = []  # (x, y, colour, [labels]) of the fault onsets, merged when within a pixel
    for i, (r, lab) in enumerate(zip(runs, labels)):
        c = COLORS[i % len(COLORS)]
        f = series(r).path_xy([("x_d_m", "y_d_m"), ("x_m", "y_m")], per_px, t0) if i else first
        if i and (series(r).values("x_d_m"), series(r).values("y_d_m")) != ref:
            plots.append(f"{gq(f)} using 'x_d_m':'y_d_m' with lines lw 1.5 dt 2 lc rgb '{c}' title {gq('desired (' + lab + ')')}")
        plots.append(f"{gq(f)} using 'x_m':'y_m' with lines lc rgb '{c}' title {gq(lab)}")
        t_on = onset_of(r)
        if t_on is not None:
            k = min(range(len(series(r).t)), key=lambda j: abs(series(r).t[j] - t_on))
            x, y = series(r).values("x_m")[k], series(r).values("y_m")[k]
            near = [m for m in marks if max(abs(m[0] - x), abs(m[1] - y)) <= PIXEL_TOLERANCE * per_px]
            if near:
                near[0][3].append(lab)
            else:
                marks.append((x, y, c, [lab]))
    for x, y, c, labs in marks:
        colour = c if len(labs) == 1 else "black"
        plots.append(f"'+' every ::0::0 using ({x!r}):({y!r}) with points pt 7 ps 2 lc rgb '{colour}' "
                     f"title {gq('fault onset (' + ', '.join(labs) + ')')}")
    plots.append(f"{gq(first)} every ::0::0 using 'x_m':'y_m' with points pt 5 ps 2 lc rgb 'black' title 'start'")
    gnuplot(f"set title {gq(title)}\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\n"
            f"set xrange [{x0!r}:{x1!r}]\nset yrange [{y0!r}:{y1!r}]\n"
            f"set key outside right\nplot " + ", \\\n  ".join(plots), out_base)


def error_panels(run_dirs, titles, out_base, title):
    """x_e, y_e, psi_e, P_e against time, one panel per run (Fig. 4a/4b)."""
    n = len(run_dirs)
    s = f"set multiplot layout 1,{n} title {gq(title)}\n"
    cols = ["e_x_m", "e_y_m", "e_psi_rad", "e_pos_m"]
    s += key_below(len(cols) + max(bool(onsets_of(r)) for r in run_dirs))
    for r, t in zip(run_dirs, titles):
        f = gq(series(r).against_time(cols, onset_of(r)))
        arrows, key = onset_marks(onsets_of(r))
        s += "unset arrow\nunset label\n" + arrows
        s += (f"set title {gq(t)}\n{XLABEL_T}set ylabel 'error [m], heading [rad]'\n"
              f"plot {f} using 't_s':'e_x_m' with lines title 'x_e [m]', "
              f"'' using 't_s':'e_y_m' with lines title 'y_e [m]', "
              f"'' using 't_s':'e_psi_rad' with lines title 'psi_e [rad]', "
              f"'' using 't_s':'e_pos_m' with lines lw 2 title 'P_e [m]'" + (f", {key}" if key else "") + "\n")
    gnuplot(s + "unset multiplot", out_base)


def delivered_differs(run_dir, i, w):
    q, om = series(run_dir).values(f"qdot_{i}_{w}_rad_s"), series(run_dir).values(f"omega_{i}_{w}_rad_s")
    return any(abs(a - b) > DELIVERED_DIFFERS_rad_s for a, b in zip(q, om))


def wheel_range(run_dirs):
    """One y-range for every wheel panel of a figure: all commanded and delivered speeds, padded by 5 %."""
    vals = [v for r in run_dirs for i, w in enumerate(WHEELS, 1)
            for c in (f"qdot_{i}_{w}_rad_s", f"omega_{i}_{w}_rad_s") for v in series(r).values(c)]
    lo, hi = min(vals), max(vals)
    pad = 0.05 * (hi - lo) if hi > lo else max(1.0, abs(hi)) * 0.1
    return lo - pad, hi + pad


def wheel_panels(run_dirs, titles, out_base, title):
    """Commanded speeds of all four wheels, and the delivered ones where they differ (a dead wheel's 0), the faulty
    wheels and the onset marked; the panels share one y-scale."""
    n = len(run_dirs)
    lo, hi = wheel_range(run_dirs)
    entries = max(sum(1 + delivered_differs(r, i, w) for i, w in enumerate(WHEELS, 1)) + bool(onsets_of(r))
                  for r in run_dirs)
    s = f"set multiplot layout 1,{n} title {gq(title)}\n{key_below(entries)}set yrange [{lo!r}:{hi!r}]\n"
    for r, t in zip(run_dirs, titles):
        health = final_health(r)
        cols = [c for i, w in enumerate(WHEELS, 1) for c in (f"qdot_{i}_{w}_rad_s", f"omega_{i}_{w}_rad_s")]
        f = gq(series(r).against_time(cols, onset_of(r)))
        arrows, key = onset_marks(onsets_of(r))
        s += "unset arrow\nunset label\n" + arrows
        s += f"set title {gq(t)}\n{XLABEL_T}set ylabel 'wheel speed [rad/s]'\nplot "
        curves = []
        for i, w in enumerate(WHEELS, 1):
            style = "lw 3 dt 3" if health[w] < 1 else "lw 1.5"
            label = f"{i} {w.replace('_', ' ')}{health_tag(health[w])}"
            c = f"lc {i}"  # gnuplot's colour of line type i: a wheel's two lines share it
            if delivered_differs(r, i, w):
                curves.append(f"{f} using 't_s':'qdot_{i}_{w}_rad_s' with lines {style} {c} title {gq(label + ' commanded')}")
                curves.append(f"{f} using 't_s':'omega_{i}_{w}_rad_s' with lines lw 1 {c} title {gq(label + ' delivered')}")
            else:
                curves.append(f"{f} using 't_s':'qdot_{i}_{w}_rad_s' with lines {style} {c} title {gq(label)}")
        s += ", \\\n  ".join(curves + ([key] if key else [])) + "\n"
    gnuplot(s + "unset multiplot", out_base)


def overlay_onsets(runs, labels):
    """The runs' health changes, each time once: (set-commands, plot-clause or None); the legend names the runs
    a time belongs to unless it is every run's."""
    at = {}
    for r, lab in zip(runs, labels):
        for t in onsets_of(r):
            at.setdefault(t, []).append(lab)
    return onset_marks(list(at), at, len(runs))


def overlay_errors(runs, labels, out_base):
    """Position error and heading error of several runs, overlaid."""
    arrows, key = overlay_onsets(runs, labels)
    s = "set multiplot layout 2,1 title 'Tracking errors'\nset key outside right\n" + arrows
    for col, ylabel in (("e_pos_m", "position error P_e [m]"), ("e_psi_rad", "heading error psi_e [rad]")):
        plots = []
        for i, (r, lab) in enumerate(zip(runs, labels)):
            f = gq(series(r).against_time([col], onset_of(r)))
            plots.append(f"{f} using 't_s':'{col}' with lines lc rgb '{COLORS[i % len(COLORS)]}' title {gq(lab)}")
        s += f"{XLABEL_T}set ylabel {gq(ylabel)}\nplot " + ", ".join(plots + ([key] if key else [])) + "\n"
    gnuplot(s + "unset multiplot", out_base)


def overlay_wheels(runs, labels, out_base):
    """Commanded speed of each wheel, and the delivered one where it differs, one panel per wheel, several runs
    overlaid; the four panels share one y-scale."""
    lo, hi = wheel_range(runs)
    arrows, key = overlay_onsets(runs, labels)
    entries = max(sum(1 + delivered_differs(r, i, w) for r in runs) for i, w in enumerate(WHEELS, 1)) + (key is not None)
    s = f"set multiplot layout 2,2 title 'Wheel speeds'\n{key_below(entries)}set yrange [{lo!r}:{hi!r}]\n" + arrows
    for i, w in enumerate(WHEELS, 1):
        col, dcol = f"qdot_{i}_{w}_rad_s", f"omega_{i}_{w}_rad_s"
        plots = []
        for j, (r, lab) in enumerate(zip(runs, labels)):
            f = gq(series(r).against_time([col, dcol], onset_of(r)))
            c = f"lc rgb '{COLORS[j % len(COLORS)]}'"
            name = lab + health_tag(final_health(r)[w])
            if delivered_differs(r, i, w):
                plots.append(f"{f} using 't_s':'{col}' with lines dt 2 {c} title {gq(name + ' commanded')}")
                plots.append(f"{f} using 't_s':'{dcol}' with lines {c} title {gq(name + ' delivered')}")
            else:
                plots.append(f"{f} using 't_s':'{col}' with lines {c} title {gq(name)}")
        s += (f"set title {gq(f'wheel {i} ({w})')}\n{XLABEL_T}set ylabel '[rad/s]'\nplot "
              + ", ".join(plots + ([key] if key else [])) + "\n")
    gnuplot(s + "unset multiplot", out_base)


def pair_panels(sweep_dir, cfg, out_base, title):
    """One panel per wheel pair: x_e and y_e against time (Fig. 5/S7, 6/S8)."""
    with open(os.path.join(sweep_dir, "runs.jsonl")) as f:
        runs = [r for r in map(json.loads, f) if r["configuration"] == cfg and r.get("active_pair")]
    by_pair = {r["active_pair"]: case_dir(sweep_dir, r["case"]) for r in runs}
    s = f"set multiplot layout 2,3 title {gq(title)}\n" + key_below(2 + any(onsets_of(by_pair[p]) for p in PAIRS))
    for p in PAIRS:
        d = by_pair[p]
        f = gq(series(d).against_time(["e_x_m", "e_y_m"], onset_of(d)))
        arrows, key = onset_marks(onsets_of(d))
        s += "unset arrow\nunset label\n" + arrows
        s += (f"set title {gq(PAIR_TITLE[p])}\n{XLABEL_T}set ylabel 'error [m]'\n"
              f"plot {f} using 't_s':'e_x_m' with lines title 'x_e', '' using 't_s':'e_y_m' with lines title 'y_e'"
              + (f", {key}" if key else "") + "\n")
    gnuplot(s + "unset multiplot", out_base)


def paper(runs_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    t12 = os.path.join(runs_dir, "table12")
    with open(os.path.join(t12, "runs.jsonl")) as f:
        rows = [json.loads(line) for line in f]
    one = {(r["allocation"], r["failed_wheels"][0]): case_dir(t12, r["case"]) for r in rows}
    pinv, weighted = one[("pinv", 1)], one[("weighted_pinv", 1)]
    o = lambda n: os.path.join(out_dir, n)
    path_figure([pinv, weighted], ["pinv", "weighted pinv"], o("path_one_fault"),
                "Circle, configuration 4, actuator 1 fails at 20 s: desired and actual paths")
    error_panels([pinv, weighted], ["(a) pseudo-inverse", "(b) weighted pseudo-inverse"], o("errors_one_fault"),
                 "Tracking errors, actuator 1 fails at 20 s (configuration 4)")
    wheel_panels([pinv, weighted], ["pseudo-inverse", "weighted pseudo-inverse"], o("wheel_speeds_one_fault"),
                 "Effect of the failure of actuator 1 on the other three wheels")
    for cfg in (1, 2, 3, 4):
        pair_panels(os.path.join(runs_dir, "table3"), cfg, o(f"setpoint_two_faults_config{cfg}"),
                    f"Two faults, set-point control with LOS, configuration {cfg}")
        pair_panels(os.path.join(runs_dir, "table4"), cfg, o(f"circle_two_faults_config{cfg}"),
                    f"Two faults, circle tracking with LOS, configuration {cfg}")


def run(run_dirs, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    for r in run_dirs:
        if not os.path.exists(os.path.join(r, "timeseries.csv")):
            sys.exit(f"error: {os.path.join(r, 'timeseries.csv')} not found (run ftcsim run SCENARIO --timeseries --out {r})")
    o = lambda n: os.path.join(out_dir, n)
    labels = [run_label(r) for r in run_dirs]
    if len(set(labels)) < len(labels):  # the same scenario twice: tell the runs apart by their directories
        labels = [f"{lab} ({os.path.basename(os.path.abspath(r))})" for lab, r in zip(labels, run_dirs)]
    if len(run_dirs) == 1:
        path_figure(run_dirs, ["actual"], o("path"), "Desired and actual path")
        error_panels(run_dirs, ["tracking errors"], o("errors"), labels[0])
        wheel_panels(run_dirs, ["wheel speeds"], o("wheel_speeds"), labels[0])
    else:
        path_figure(run_dirs, labels, o("path"), "Desired and actual paths")
        overlay_errors(run_dirs, labels, o("errors"))
        overlay_wheels(run_dirs, labels, o("wheel_speeds"))


def with_tmp(fn, *args):
    Series.tmp = tempfile.mkdtemp(prefix="ftcsim_plot_")
    try:
        fn(*args)
    finally:
        shutil.rmtree(Series.tmp, ignore_errors=True)


if __name__ == "__main__":
    argv = sys.argv[1:]
    if len(argv) == 3 and argv[0] == "paper":
        with_tmp(paper, argv[1], argv[2])
    elif len(argv) >= 2 and argv[0] == "run":
        rest, out = argv[1:], None
        if "--out" in rest:
            i = rest.index("--out")
            if i + 1 >= len(rest):
                sys.exit("error: --out needs a directory")
            out, rest = rest[i + 1], rest[:i] + rest[i + 2:]
        elif len(rest) == 2 and not os.path.exists(os.path.join(rest[1], "timeseries.csv")):
            rest, out = rest[:1], rest[1]  # the older form: RUN_DIR OUT_DIR
        if not rest:
            sys.exit("error: no run directory given")
        with_tmp(run, rest, out or (os.path.join(rest[0], "figures") if len(rest) == 1 else "figures"))
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
