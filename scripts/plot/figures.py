#!/usr/bin/env python3
"""Figures like the paper's, drawn by gnuplot (Debian's gnuplot-nox) from ftcsim time series. Stdlib only.

  figures.py paper RUNS_DIR OUT_DIR   the paper's figures from a reproduce-paper.sh runs directory
                                      (table12, table3, table4 sweeps run with --per-run --timeseries)
  figures.py run RUN_DIR [OUT_DIR]    path, errors and wheel speeds of one `ftcsim run --timeseries --out RUN_DIR`
                                      (default OUT_DIR: RUN_DIR/figures)

Every figure is written as PNG and SVG.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

WHEELS = ["front_left", "rear_left", "rear_right", "front_right"]
PAIRS = ["front", "rear", "left", "right", "primary_diagonal", "secondary_diagonal"]
PAIR_TITLE = {p: f"both {p.replace('_', ' ')} wheels active" for p in PAIRS}


def gnuplot(script, out_base):
    """Runs `script` once per format; the script draws into the output set here."""
    if shutil.which("gnuplot") is None:
        sys.exit("error: gnuplot not found (Debian package gnuplot-nox; scripts/install-deps.sh installs it)")
    for term, ext in (("pngcairo size 1400,900 font 'DejaVu Sans,13' linewidth 1.5", "png"),
                      ("svg size 1400,900 font 'DejaVu Sans,13' linewidth 1.5 background rgb 'white'", "svg")):
        head = (f"set terminal {term}\nset output '{out_base}.{ext}.tmp'\n"
                "set datafile separator ','\nset datafile columnheaders\nset grid\nset key box opaque\n"
                "set autoscale xfix\n")
        with tempfile.NamedTemporaryFile("w", suffix=".gp", delete=False) as f:
            f.write(head + script + "\nunset output\n")
            path = f.name
        try:
            subprocess.run(["gnuplot", path], check=True)
        finally:
            os.unlink(path)
        os.replace(f"{out_base}.{ext}.tmp", f"{out_base}.{ext}")


def case_dir(sweep_dir, case):
    return os.path.join(sweep_dir, "cases", f"{case:06d}")


def onset_of(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    return s["phases"][1]["t_begin_s"] if len(s["phases"]) > 1 else None


def failed_wheels(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        ph = json.load(f)["phases"]
    return [WHEELS[i] for i, h in enumerate(ph[-1]["health"]) if h < 1]


def ts(run_dir):
    return os.path.join(run_dir, "timeseries.csv")


def onset_line(t):
    return "" if t is None else f"set arrow from {t}, graph 0 to {t}, graph 1 nohead dt 2 lc rgb 'gray30'\n" \
                                f"set label 'fault onset' at {t}, graph 0.04 offset 0.5,0 textcolor rgb 'gray30'\n"


def path_figure(runs, labels, out_base, title):
    """Desired and actual x-y paths, start and fault onset marked (Fig. S5)."""
    t0 = onset_of(runs[0])
    plots = [f"'{ts(runs[0])}' using 'x_d_m':'y_d_m' with lines lw 2 lc rgb 'black' title 'desired'"]
    colors = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd"]
    for r, lab, c in zip(runs, labels, colors):
        plots.append(f"'{ts(r)}' using 'x_m':'y_m' with lines lc rgb '{c}' title '{lab}'")
        if t0 is not None:
            plots.append(f"'{ts(r)}' using 'x_m':(abs(column('t_s') - {t0}) < 1e-9 ? column('y_m') : 1/0) "
                         f"with points pt 7 ps 2 lc rgb '{c}' title 'fault onset ({lab})'")
    plots.append(f"'{ts(runs[0])}' every ::0::0 using 'x_m':'y_m' with points pt 5 ps 2 lc rgb 'black' title 'start'")
    gnuplot(f"set title '{title}'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\n"
            f"set key outside right\nplot " + ", \\\n  ".join(plots), out_base)


def error_panels(run_dirs, titles, out_base, title):
    """x_e, y_e, psi_e, P_e against time, one panel per run (Fig. 4a/4b)."""
    n = len(run_dirs)
    s = f"set multiplot layout 1,{n} title '{title}'\n"
    for r, t in zip(run_dirs, titles):
        s += "unset arrow\nunset label\n" + onset_line(onset_of(r))
        s += (f"set title '{t}'\nset xlabel 't [s]'\nset ylabel 'error [m], heading [rad]'\n"
              f"plot '{ts(r)}' using 't_s':'e_x_m' with lines title 'x_e [m]', "
              f"'' using 't_s':'e_y_m' with lines title 'y_e [m]', "
              f"'' using 't_s':'e_psi_rad' with lines title 'psi_e [rad]', "
              f"'' using 't_s':'e_pos_m' with lines lw 2 title 'P_e [m]'\n")
    gnuplot(s + "unset multiplot", out_base)


def wheel_panels(run_dirs, titles, out_base, title):
    """Commanded speeds of all four wheels, the failed one and the onset marked."""
    n = len(run_dirs)
    s = f"set multiplot layout 1,{n} title '{title}'\n"
    for r, t in zip(run_dirs, titles):
        failed = failed_wheels(r)
        s += "unset arrow\nunset label\n" + onset_line(onset_of(r))
        s += f"set title '{t}'\nset xlabel 't [s]'\nset ylabel 'commanded wheel speed [rad/s]'\nplot "
        curves = []
        for i, w in enumerate(WHEELS, 1):
            tag = " (failed)" if w in failed else ""
            style = "lw 3 dt 3" if w in failed else "lw 1.5"
            label = w.replace("_", " ")
            curves.append(f"'{ts(r)}' using 't_s':'qdot_{i}_{w}_rad_s' with lines {style} title '{i} {label}{tag}'")
        s += ", \\\n  ".join(curves) + "\n"
    gnuplot(s + "unset multiplot", out_base)


def pair_panels(sweep_dir, cfg, out_base, title):
    """One panel per wheel pair: x_e and y_e against time (Fig. 5/S7, 6/S8)."""
    with open(os.path.join(sweep_dir, "runs.jsonl")) as f:
        runs = [r for r in map(json.loads, f) if r["configuration"] == cfg and r.get("active_pair")]
    by_pair = {r["active_pair"]: case_dir(sweep_dir, r["case"]) for r in runs}
    s = f"set multiplot layout 2,3 title '{title}'\nset key font ',10'\n"
    for p in PAIRS:
        d = by_pair[p]
        s += "unset arrow\nunset label\n" + onset_line(onset_of(d) if onset_of(d) else None)
        s += (f"set title '{PAIR_TITLE[p]}'\nset xlabel 't [s]'\nset ylabel 'error [m]'\n"
              f"plot '{ts(d)}' using 't_s':'e_x_m' with lines title 'x_e', '' using 't_s':'e_y_m' with lines title 'y_e'\n")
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


def run(run_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    if not os.path.exists(ts(run_dir)):
        sys.exit(f"error: {ts(run_dir)} not found (run ftcsim run SCENARIO --timeseries --out {run_dir})")
    o = lambda n: os.path.join(out_dir, n)
    path_figure([run_dir], ["actual"], o("path"), "Desired and actual path")
    error_panels([run_dir], ["tracking errors"], o("errors"), os.path.basename(os.path.abspath(run_dir)))
    wheel_panels([run_dir], ["wheel speeds"], o("wheel_speeds"), os.path.basename(os.path.abspath(run_dir)))


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "paper":
        paper(sys.argv[2], sys.argv[3])
    elif len(sys.argv) in (3, 4) and sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3] if len(sys.argv) == 4 else os.path.join(sys.argv[2], "figures"))
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
