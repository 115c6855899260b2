#!/usr/bin/env python3
"""Two failed wheels: line of sight versus the unicycle law (docs/two-fault-control.md). Standard library only.

  report.py tables RUNS_DIR OUT_DIR   setpoint.csv, circle.csv, saturation.csv, small_circles.csv, symmetry.csv,
                                      los_axis.csv, summary.md and cases.md from RUNS_DIR/{setpoint,circle,saturation}
                                      (the shipped sweeps, run with --per-run --timeseries), RUNS_DIR/small_circles
                                      (runs.csv only) and RUNS_DIR/los_axis/ (see los-axis)
  report.py los-axis FTCSIM RUNS_DIR  run the Table 3-4 sweeps, the paper's assumption searches and the
                                      widened ones (scenarios/paper/search/los_axis_table*.yaml) with both LOS
                                      axes into RUNS_DIR/los_axis/
  report.py check OUT_DIR             fail unless the numbers that docs/two-fault-control.md promises hold
  report.py figures RUNS_DIR OUT_DIR  paths of both laws, one panel per failed pair, per configuration and task
  report.py readme OUT_DIR            refresh the generated blocks of README.md and docs/two-fault-control.md
"""
import csv
import json
import math
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts", "paper"))
sys.path.insert(0, os.path.join(ROOT, "scripts", "plot"))
sys.path.insert(0, os.path.join(ROOT, "scripts", "common"))
import paper  # noqa: E402  (published tables, objective)
import figures  # noqa: E402  (gnuplot helper)
from ftcsim_out import (PAIRS, begin_marker, case_dir, read_jsonl, read_rows, replace_block, shortest,  # noqa: E402
                        write_csv)

LAWS = {"auto": "los", "unicycle": "unicycle"}
BEGIN = begin_marker("scripts/two_fault/report.py")

# The numbers that docs/two-fault-control.md promises (checked by `check`).
SETPOINT_FINAL_MAX_M = 0.02        # final position error of the centre, every set-point case
SETPOINT_SIGN_CHANGES_MAX = 2      # yaw-rate sign changes in the last SETPOINT_LAST_S
SETPOINT_LAST_S = 10.0
CIRCLE_ONSET_S = 20.0
CIRCLE_TRANSIENT_S = 5.0           # chatter counted from onset + transient
CIRCLE_HALF_MIN = 22               # cases with unicycle RMS <= CIRCLE_HALF_RATIO x LOS RMS
CIRCLE_HALF_RATIO = 0.5
CHATTER_RATIO_MAX = 0.1            # unicycle sign changes per second <= this x LOS's
SYMMETRY_REL_MAX = 1e-9            # unicycle RMS spread within a group of identical models
CONVERGED_M = 0.02                 # converged: the error stays below this from then on
SMALL_CIRCLES = 12                 # radius 1-3 m x speed 0.1-0.3 m/s; unicycle's whole-run RMS below LOS's on each


def load_runs(sweep_dir):
    """The runs of a finished sweep directory; exits when a case did not run."""
    runs = read_jsonl(os.path.join(sweep_dir, "runs.jsonl"))
    bad = [r for r in runs if r["status"] != "ok"]
    if bad:
        sys.exit(f"error: {sweep_dir}: case {bad[0]['case']} did not run: {bad[0]['error']}")
    return runs


def shortest_or_empty(v):
    return "" if v is None else shortest(v)


def series(sweep_dir, case):
    with open(os.path.join(case_dir(sweep_dir, case), "timeseries.csv"), newline="") as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def summary(sweep_dir, case):
    with open(os.path.join(case_dir(sweep_dir, case), "summary.json")) as f:
        return json.load(f)


def sign_changes(rows, t0):
    """Sign changes of the commanded yaw rate xi_c_r over t >= t0; exact zeros carry no sign."""
    n, last = 0, 0
    for r in rows:
        if r["t_s"] < t0 - 1e-9:
            continue
        v = r["xi_c_r_rad_s"]
        sg = (v > 0) - (v < 0)
        if sg:
            n += last != 0 and sg != last
            last = sg
    return n


def rms_from(rows, t0):
    e = [r["e_pos_m"] ** 2 for r in rows if r["t_s"] >= t0 - 1e-9]
    return math.sqrt(sum(e) / len(e))


def converged_at(rows):
    """First time after which e_pos stays below CONVERGED_M; None if it never does."""
    t = None
    for r in rows:
        if r["e_pos_m"] >= CONVERGED_M:
            t = None
        elif t is None:
            t = r["t_s"]
    return t


def cases(sweep_dir):
    """{(configuration, pair): {law: run}} of a two-fault sweep."""
    out = {}
    for r in load_runs(sweep_dir):
        out.setdefault((r["configuration"], r["active_pair"]), {})[LAWS[r["controller.guidance"]]] = r
    return out


def axle_columns(sweep_dir, run):
    ax = summary(sweep_dir, run["case"])["phases"][-1]["axle"]
    if ax["mode"] in ("full", "translation_only"):
        return [ax["mode"], "", "", "", ""]
    fx, fy = ax["forward_axis"]
    ang = math.degrees(math.atan2(fy, fx))
    ang = ang - 180 if ang > 90 else ang + 180 if ang <= -90 else ang  # the sign closest to body +x
    px, py = (0.0 + round(v, 12) for v in ax["axle_point_m"])
    cond = shortest(ax["lookahead_condition"]) if ax["mode"] == "centre_lookahead" else ""
    return [ax["mode"], shortest(px), shortest(py), shortest(round(ang, 9) + 0.0), cond]


AXLE_HEADER = ["axle_mode", "axle_point_x_m", "axle_point_y_m", "forward_axis_deg", "lookahead_condition"]


def capture_radius(sweep_dir, run):
    """controller.unicycle.capture_radius [m] of a case, from its resolved scenario."""
    with open(os.path.join(case_dir(sweep_dir, run["case"]), "scenario.resolved.yaml")) as f:
        m = re.search(r"^    capture_radius: (\S+)", f.read(), re.M)
    return m.group(1)


def setpoint_table(sweep_dir, out_path, limit=False):
    header = ["configuration", "active_pair", "failed_wheels"] + AXLE_HEADER + ["capture_radius_m"]
    for law in ("los", "unicycle"):
        header += [f"{law}_final_error_m", f"{law}_rms_pos_m", f"{law}_converged_at_s",
                   f"{law}_yaw_sign_changes_last_{int(SETPOINT_LAST_S)}s", f"{law}_peak_wheel_speed_rad_s"]
        if limit:
            header += [f"{law}_saturated_time_s"]
    rows = []
    for (cfg, pair), by in sorted(cases(sweep_dir).items(), key=lambda kv: (kv[0][0], PAIRS.index(kv[0][1]))):
        row = [cfg, pair, ";".join(map(str, by["unicycle"]["failed_wheels"]))] + axle_columns(sweep_dir, by["unicycle"])
        row.append(capture_radius(sweep_dir, by["unicycle"]))
        for law in ("los", "unicycle"):
            r = by[law]
            ts = series(sweep_dir, r["case"])
            t_end = ts[-1]["t_s"]
            row += [shortest(ts[-1]["e_pos_m"]), shortest(r["metrics"]["rms"]["pos"]), shortest_or_empty(converged_at(ts)),
                    sign_changes(ts, t_end - SETPOINT_LAST_S),
                    shortest(max(w["peak_commanded_rad_s"] for w in r["wheels"].values()))]
            if limit:
                row += [shortest(sum(w["saturated_time_s"] for w in r["wheels"].values()))]
        rows.append(row)
    write_csv(out_path, rows, header=header)


def circle_table(sweep_dir, out_path):
    header = ["configuration", "active_pair", "failed_wheels"] + AXLE_HEADER + [
        "los_rms_pos_after_onset_m", "unicycle_rms_pos_after_onset_m", "rms_ratio_unicycle_to_los",
        "los_yaw_sign_changes_per_s", "unicycle_yaw_sign_changes_per_s"]
    rows = []
    for (cfg, pair), by in sorted(cases(sweep_dir).items(), key=lambda kv: (kv[0][0], PAIRS.index(kv[0][1]))):
        row = [cfg, pair, ";".join(map(str, by["unicycle"]["failed_wheels"]))] + axle_columns(sweep_dir, by["unicycle"])
        rms, rate = {}, {}
        for law in ("los", "unicycle"):
            ts = series(sweep_dir, by[law]["case"])
            t0 = CIRCLE_ONSET_S + CIRCLE_TRANSIENT_S
            rms[law] = rms_from(ts, CIRCLE_ONSET_S)
            rate[law] = sign_changes(ts, t0) / (ts[-1]["t_s"] - t0)
        row += [shortest(rms["los"]), shortest(rms["unicycle"]), shortest(rms["unicycle"] / rms["los"]), shortest(rate["los"]),
                shortest(rate["unicycle"])]
        rows.append(row)
    write_csv(out_path, rows, header=header)


def small_circles_table(sweep_dir, out_path):
    """Whole-run RMS position error of both laws on every small circle (scenarios/sweeps/two_fault_small_circles.yaml)."""
    by = {}
    for r in load_runs(sweep_dir):
        m = re.search(r"radius: ([0-9.]+), speed: ([0-9.]+)", r.get("trajectory") or "")
        if not m:
            sys.exit(f"error: {sweep_dir}: case {r['case']}: expected a trajectory axis value with 'radius: R, speed: V', "
                     f"got {r.get('trajectory')!r}")
        key = (r["configuration"], r["active_pair"], float(m.group(1)), float(m.group(2)))
        by.setdefault(key, {})[LAWS[r["controller.guidance"]]] = r
    rows = []
    for (cfg, pair, radius, speed), d in sorted(by.items(), key=lambda kv: (kv[0][0], PAIRS.index(kv[0][1]), kv[0][2:])):
        los, uni = d["los"]["metrics"]["rms"]["pos"], d["unicycle"]["metrics"]["rms"]["pos"]
        rows.append([cfg, pair, shortest(radius), shortest(speed), shortest(los), shortest(uni), shortest(uni / los)])
    write_csv(out_path, rows, header=["configuration", "active_pair", "radius_m", "speed_m_s", "los_rms_pos_m",
                                      "unicycle_rms_pos_m", "rms_ratio_unicycle_to_los"])


def symmetry_table(runs_dir, out_path):
    """Cases with the same constraint c are the same model under the unicycle law: their RMS must agree."""
    rows = []
    for task in ("setpoint", "circle"):
        d = os.path.join(runs_dir, task)
        groups = {}
        for (cfg, pair), by in cases(d).items():
            c = summary(d, by["unicycle"]["case"])["phases"][-1]["axle"]["constraint_c"]
            groups.setdefault(tuple(round(v, 9) + 0.0 for v in c), []).append((cfg, pair, by))
        for key, members in sorted(groups.items(), key=lambda kv: (kv[1][0][0], PAIRS.index(kv[1][0][1]))):
            if len(members) < 2:
                continue
            spread = {}
            for law in ("los", "unicycle"):
                v = [m[2][law]["metrics"]["rms"]["pos"] for m in members]
                spread[law] = (max(v) - min(v)) / max(v)
            rows.append([task, " ".join(f"{m[0]}/{m[1]}" for m in sorted(members, key=lambda m: m[0])),
                         " ".join(shortest(x) for x in key), shortest(spread["los"]), shortest(spread["unicycle"])])
    write_csv(out_path, rows, header=["task", "cases_configuration_per_active_pair", "constraint_c",
                                      "los_rms_rel_spread", "unicycle_rms_rel_spread"])


# ---------------------------------------------------------------- which LOS axis fits the paper

GRIDS = (("paper", "table{t}.yaml"), ("wide", "los_axis_table{t}.yaml"))  # under scenarios/paper/search/


def los_axis_runs(ftcsim, runs_dir):
    out = os.path.join(runs_dir, "los_axis")
    sweeps = [("table", "table{t}.yaml")] + [(f"search_{g}", os.path.join("search", f)) for g, f in GRIDS]
    for axis in ("body_x", "forward"):
        for t in (3, 4):
            for kind, sweep in sweeps:
                subprocess.run([ftcsim, "sweep", os.path.join(ROOT, "scenarios", "paper", sweep.format(t=t)), "-q",
                                "--set", f"controller.los_axis={axis}", "--out",
                                os.path.join(out, f"{kind}{t}_{axis}")], check=True)


def grid_value(key):
    """A grouping key back to its value; grid labels are text ("5", "[1, 1, 0]")."""
    v = json.loads(key)
    return json.loads(v) if isinstance(v, str) else v


def at_grid_edge(groups, params, point):
    """Names of the parameters whose best value lies on the edge of the searched grid (any component)."""
    edge = []
    for i, p in enumerate(params):
        values = [grid_value(k[i]) for k in groups]
        best = grid_value(point[i])
        if isinstance(best, list):
            comps = range(len(best))
            hit = any(best[c] in (min(v[c] for v in values), max(v[c] for v in values)) for c in comps
                      if len({v[c] for v in values}) > 1)
        else:
            hit = len(set(values)) > 1 and best in (min(values), max(values))
        if hit:
            edge.append(p)
    return edge


def best_over_search(search_dir, t, pub):
    """(mean ln^2 at the best point, the point as text, the parameters at the grid's edge) of one search."""
    params = paper.SEARCH_PARAMS[str(t)]
    groups = {}
    for r in read_jsonl(os.path.join(search_dir, "runs.jsonl")):
        groups.setdefault(tuple(json.dumps(r[p]) for p in params), []).append(r)
    best, point = min((paper.log_objective(paper.ours_two_fault(g), pub), k) for k, g in groups.items())
    return (best, " ".join(f"{p}={grid_value(v)}" for p, v in zip(params, point)),
            " ".join(at_grid_edge(groups, params, point)) or "none")


def los_axis_table(runs_dir, out_path):
    header = ["table", "los_axis", "typical_factor_at_paper_assumptions", "median_rel_diff", "cells_within_10pct",
              "cells_within_50pct", "cells"]
    for g, _ in GRIDS:
        header += [f"best_typical_factor_{g}_grid", f"best_point_{g}_grid", f"best_at_edge_{g}_grid"]
    rows = []
    sums = {}
    d = os.path.join(runs_dir, "los_axis")
    for t in (3, 4):
        pub = paper.published(t)
        for axis in ("body_x", "forward"):
            ours = paper.ours_two_fault(read_jsonl(os.path.join(d, f"table{t}_{axis}", "runs.jsonl")))
            obj = paper.log_objective(ours, pub)
            rel = [abs(ours[k] - p) / p for k, (p, _) in pub.items()]
            row = [t, axis, shortest(math.exp(math.sqrt(obj))), shortest(statistics.median(rel)), sum(x <= 0.1 for x in rel),
                   sum(x <= 0.5 for x in rel), len(rel)]
            acc = sums.setdefault(axis, {"obj": 0.0, "n": 0, "w10": 0, "w50": 0})
            acc["obj"] += obj * len(pub)
            acc["n"] += len(pub)
            acc["w10"] += sum(x <= 0.1 for x in rel)
            acc["w50"] += sum(x <= 0.5 for x in rel)
            for g, _ in GRIDS:
                best, point, edge = best_over_search(os.path.join(d, f"search_{g}{t}_{axis}"), t, pub)
                acc[g] = acc.get(g, 0.0) + best * len(pub)
                row += [shortest(math.exp(math.sqrt(best))), point, edge]
            rows.append(row)
    for axis, acc in sums.items():
        row = ["3+4", axis, shortest(math.exp(math.sqrt(acc["obj"] / acc["n"]))), "", acc["w10"], acc["w50"], acc["n"]]
        for g, _ in GRIDS:
            row += [shortest(math.exp(math.sqrt(acc[g] / acc["n"]))), "each table at its own best", ""]
        rows.append(row)
    write_csv(out_path, rows, header=header)


# ---------------------------------------------------------------- summary, check, readme

def f3(x):
    return f"{float(x):.3g}"


def summary_md(out_dir):
    sp = read_rows(os.path.join(out_dir, "setpoint.csv"))
    ci = read_rows(os.path.join(out_dir, "circle.csv"))
    sa = read_rows(os.path.join(out_dir, "saturation.csv"))
    sm = read_rows(os.path.join(out_dir, "small_circles.csv"))
    sy = read_rows(os.path.join(out_dir, "symmetry.csv"))
    la = read_rows(os.path.join(out_dir, "los_axis.csv"))
    L = []
    L.append("Two failed wheels, line of sight (`guidance: auto`) vs `guidance: unicycle`; 4 configurations x 6 "
             "failed pairs per task, generated by scripts/two-fault.sh from scenarios/sweeps/two_fault_*.yaml.")
    L.append("")
    fin = [float(r["unicycle_final_error_m"]) for r in sp]
    los_fin = [float(r["los_final_error_m"]) for r in sp]
    sc = [int(r[f"unicycle_yaw_sign_changes_last_{int(SETPOINT_LAST_S)}s"]) for r in sp]
    los_sc = [int(r[f"los_yaw_sign_changes_last_{int(SETPOINT_LAST_S)}s"]) for r in sp]
    L.append(f"- **Set-point** (3 m, 30 s): final error {f3(min(fin))}-{f3(max(fin))} m with unicycle, inside its "
             f"{f3(float(sp[0]['capture_radius_m']) * 1e3)}-mm capture radius (LOS {f3(min(los_fin))}-{f3(max(los_fin))} m); "
             f"{sum(f < SETPOINT_FINAL_MAX_M for f in fin)}/24 below {SETPOINT_FINAL_MAX_M} m (LOS "
             f"{sum(f < SETPOINT_FINAL_MAX_M for f in los_fin)}/24). Yaw-rate sign changes in the last "
             f"{int(SETPOINT_LAST_S)} s: at most {max(sc)} (LOS up to {max(los_sc)}).")
    ratio = [float(r["rms_ratio_unicycle_to_los"]) for r in ci]
    L.append(f"- **Circle** (Table 4 base, faults at 20 s): RMS position error after the onset below LOS's in "
             f"{sum(x < 1 for x in ratio)}/24 cases, <= {CIRCLE_HALF_RATIO} x LOS's in "
             f"{sum(x <= CIRCLE_HALF_RATIO for x in ratio)}/24; ratio {f3(min(ratio))}-{f3(max(ratio))} "
             f"(median {f3(statistics.median(ratio))}). Yaw-rate sign changes per second after "
             f"{int(CIRCLE_ONSET_S + CIRCLE_TRANSIENT_S)} s: LOS up to "
             f"{f3(max(float(r['los_yaw_sign_changes_per_s']) for r in ci))}, unicycle up to "
             f"{f3(max(float(r['unicycle_yaw_sign_changes_per_s']) for r in ci))}.")
    conv = [float(r["unicycle_converged_at_s"]) for r in sa if r["unicycle_converged_at_s"]]
    sat_fin = [float(r["unicycle_final_error_m"]) for r in sa]
    L.append(f"- **Saturation** (10 rad/s wheels): unicycle converges (error < {CONVERGED_M} m for good) in "
             f"{len(conv)}/24 set-point cases, after {f3(min(conv))}-{f3(max(conv))} s (median "
             f"{f3(statistics.median(conv))} s); final error <= {f3(max(sat_fin))} m; peak commanded wheel speed "
             f"{f3(max(float(r['unicycle_peak_wheel_speed_rad_s']) for r in sa))} rad/s. LOS converges in "
             f"{sum(1 for r in sa if r['los_converged_at_s'])}/24.")
    small = [float(r["rms_ratio_unicycle_to_los"]) for r in sm]
    worst = max(sm, key=lambda r: float(r["rms_ratio_unicycle_to_los"]))
    L.append(f"- **Small circles** (radius 1-3 m at 0.1-0.3 m/s, {len(sm) // 24} circles x 24 cases, the Table 4 "
             f"start relative to each): whole-run RMS position error below LOS's in {sum(x < 1 for x in small)}/"
             f"{len(sm)}; ratio {f3(min(small))}-{f3(max(small))} (median {f3(statistics.median(small))}), the worst "
             f"configuration {worst['configuration']}, {worst['active_pair'].replace('_', ' ')} active, "
             f"r = {worst['radius_m']} m at {worst['speed_m_s']} m/s.")
    uni_sp = [float(r["unicycle_rms_rel_spread"]) for r in sy]
    los_sp = [float(r["los_rms_rel_spread"]) for r in sy]
    L.append(f"- **Identical models** (same constraint c, {len(sy)} groups): RMS spread up to {max(uni_sp):.1e} "
             f"with unicycle, {max(los_sp):.1e} with LOS.")
    L.append("")
    L.append("| mode of the virtual axle | cases (of 24 per task) | law |")
    L.append("|---|---|---|")
    modes = {}
    for r in sp:
        modes[r["axle_mode"]] = modes.get(r["axle_mode"], 0) + 1
    law = {"centre_lookahead": "centre driven straight at the reference (feedback linearisation)",
           "axle_at_centre": "alignment phase then Kanayama (moving reference), Aicardi polar law (set-point)",
           "translation_only": "translation of eq. (12), r = 0"}
    for m, n in sorted(modes.items()):
        L.append(f"| {m} | {n} | {law.get(m, '')} |")
    L.append("")
    L.append("Which axis LOS should turn toward the aim point, scored against the paper's Tables 3-4 (typical "
             "factor = exp(sqrt(mean ln^2(ftcsim / published))), 1 is a perfect fit):")
    L.append("")
    L.append("| table | los_axis | at the paper assumptions | within 10 % | within 50 % | best, paper's search grid "
             "| at | best, widened grid | at |")
    L.append("|---|---|---|---|---|---|---|---|---|")
    for r in la:
        def where(g):
            e = r[f"best_at_edge_{g}_grid"]
            return r[f"best_point_{g}_grid"] + (f" (edge: {e})" if e and e != "none" else "")
        L.append(f"| {r['table']} | {r['los_axis']} | {f3(r['typical_factor_at_paper_assumptions'])} | "
                 f"{r['cells_within_10pct']}/{r['cells']} | {r['cells_within_50pct']}/{r['cells']} | "
                 f"{f3(r['best_typical_factor_paper_grid'])} | {where('paper')} | "
                 f"{f3(r['best_typical_factor_wide_grid'])} | {where('wide')} |")
    L.append("")
    L.append("The paper scenarios stay on `body_x`; why: docs/two-fault-control.md, \"Which axis LOS should aim\".")
    return "\n".join(L) + "\n"


def cases_md(out_dir):
    """Every case: the circle and set-point comparisons and the saturated set-point times."""
    sp = read_rows(os.path.join(out_dir, "setpoint.csv"))
    ci = read_rows(os.path.join(out_dir, "circle.csv"))
    sa = read_rows(os.path.join(out_dir, "saturation.csv"))
    last = f"yaw_sign_changes_last_{int(SETPOINT_LAST_S)}s"
    L = ["Every case (results/two_fault/*.csv). Axle point P [m] and forward axis [deg] in the body frame; "
         "cond.: condition number of the centre map (SI units).", ""]
    L.append("| config | active pair | axle mode | P [m] | axis [deg] | cond. | set-point final [m], LOS / unicycle "
             "| sign changes last 10 s, LOS / unicycle | circle RMS after onset [m], LOS / unicycle | ratio "
             "| circle sign changes/s, LOS / unicycle | 10 rad/s: converged at [s] | 10 rad/s final [m] |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for a, b, c in zip(sp, ci, sa):
        assert (a["configuration"], a["active_pair"]) == (b["configuration"], b["active_pair"]) == \
            (c["configuration"], c["active_pair"])
        p = f"({f3(a['axle_point_x_m'])}, {f3(a['axle_point_y_m'])})" if a["axle_point_x_m"] else ""
        L.append(f"| {a['configuration']} | {a['active_pair'].replace('_', ' ')} | {a['axle_mode'].replace('_', ' ')} "
                 f"| {p} | {f3(a['forward_axis_deg']) if a['forward_axis_deg'] else ''} "
                 f"| {f3(a['lookahead_condition']) if a['lookahead_condition'] else ''} "
                 f"| {f3(a['los_final_error_m'])} / {f3(a['unicycle_final_error_m'])} "
                 f"| {a['los_' + last]} / {a['unicycle_' + last]} "
                 f"| {f3(b['los_rms_pos_after_onset_m'])} / {f3(b['unicycle_rms_pos_after_onset_m'])} "
                 f"| {f3(b['rms_ratio_unicycle_to_los'])} "
                 f"| {f3(b['los_yaw_sign_changes_per_s'])} / {f3(b['unicycle_yaw_sign_changes_per_s'])} "
                 f"| {f3(c['unicycle_converged_at_s']) if c['unicycle_converged_at_s'] else 'never'} "
                 f"| {f3(c['unicycle_final_error_m'])} |")
    return "\n".join(L) + "\n"


def tables(runs_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    setpoint_table(os.path.join(runs_dir, "setpoint"), os.path.join(out_dir, "setpoint.csv"))
    circle_table(os.path.join(runs_dir, "circle"), os.path.join(out_dir, "circle.csv"))
    setpoint_table(os.path.join(runs_dir, "saturation"), os.path.join(out_dir, "saturation.csv"), limit=True)
    small_circles_table(os.path.join(runs_dir, "small_circles"), os.path.join(out_dir, "small_circles.csv"))
    symmetry_table(runs_dir, os.path.join(out_dir, "symmetry.csv"))
    los_axis_table(runs_dir, os.path.join(out_dir, "los_axis.csv"))
    for name, text in (("summary.md", summary_md(out_dir)), ("cases.md", cases_md(out_dir))):
        path = os.path.join(out_dir, name)
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)


def check(out_dir):
    problems = []
    sp = read_rows(os.path.join(out_dir, "setpoint.csv"))
    ci = read_rows(os.path.join(out_dir, "circle.csv"))
    sa = read_rows(os.path.join(out_dir, "saturation.csv"))
    sm = read_rows(os.path.join(out_dir, "small_circles.csv"))
    sy = read_rows(os.path.join(out_dir, "symmetry.csv"))
    for name, rows in (("setpoint", sp), ("circle", ci), ("saturation", sa)):
        if len(rows) != 24:
            problems.append(f"{name}: {len(rows)} cases, want 24")
    if len(sm) != SMALL_CIRCLES * 24:
        problems.append(f"small circles: {len(sm)} cases, want {SMALL_CIRCLES * 24}")
    for r in sm:
        if not float(r["rms_ratio_unicycle_to_los"]) < 1:
            problems.append(f"small circle configuration {r['configuration']}, {r['active_pair']} active, r = "
                            f"{r['radius_m']} m at {r['speed_m_s']} m/s: whole-run RMS ratio {r['rms_ratio_unicycle_to_los']}")
    for r in sp + sa:
        case = f"configuration {r['configuration']}, {r['active_pair']} active"
        if not float(r["unicycle_final_error_m"]) < SETPOINT_FINAL_MAX_M:
            problems.append(f"set-point {case}: final error {r['unicycle_final_error_m']} m")
        if not r["unicycle_converged_at_s"]:
            problems.append(f"set-point {case}: never converges")
    for r in sp:
        n = int(r[f"unicycle_yaw_sign_changes_last_{int(SETPOINT_LAST_S)}s"])
        if n > SETPOINT_SIGN_CHANGES_MAX:
            problems.append(f"set-point configuration {r['configuration']}, {r['active_pair']}: {n} sign changes")
    for r in sa:
        if float(r["unicycle_peak_wheel_speed_rad_s"]) > 10 * (1 + 1e-12):
            problems.append(f"saturation {r['configuration']}/{r['active_pair']}: wheel command above 10 rad/s")
    half = 0
    for r in ci:
        case = f"circle configuration {r['configuration']}, {r['active_pair']} active"
        ratio = float(r["rms_ratio_unicycle_to_los"])
        if not ratio < 1:
            problems.append(f"{case}: RMS ratio {ratio}")
        half += ratio <= CIRCLE_HALF_RATIO
        if float(r["unicycle_yaw_sign_changes_per_s"]) > CHATTER_RATIO_MAX * float(r["los_yaw_sign_changes_per_s"]):
            problems.append(f"{case}: {r['unicycle_yaw_sign_changes_per_s']} sign changes/s vs LOS "
                            f"{r['los_yaw_sign_changes_per_s']}")
    if half < CIRCLE_HALF_MIN:
        problems.append(f"circle: only {half}/24 cases at <= {CIRCLE_HALF_RATIO} x LOS")
    for r in sy:
        if float(r["unicycle_rms_rel_spread"]) > SYMMETRY_REL_MAX:
            problems.append(f"symmetry {r['task']} {r['cases_configuration_per_active_pair']}: spread "
                            f"{r['unicycle_rms_rel_spread']}")
    if not sy:
        problems.append("symmetry: no group of identical models found")
    for p in problems:
        print("FAIL " + p, file=sys.stderr)
    print(f"two-fault checks: {len(problems)} problem(s)")
    sys.exit(1 if problems else 0)


def draw(runs_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    for task, title, mark in (("setpoint", "set-point 3 m away", "target"),
                              ("circle", "circle, faults at 20 s", "start of the reference")):
        d = os.path.join(runs_dir, task)
        by_case = cases(d)
        for cfg in (1, 2, 3, 4):
            head = (f"Two failed wheels, {title}, configuration {cfg}: line of sight (red), unicycle (blue), "
                    f"reference (gray), o: {mark}")
            s = f"set multiplot layout 2,3 title {figures.gq(head)}\nunset key\nset size ratio -1\n"
            for pair in PAIRS:
                by = by_case[(cfg, pair)]
                lo = figures.ts(case_dir(d, by["los"]["case"]))
                un = figures.ts(case_dir(d, by["unicycle"]["case"]))
                mode = summary(d, by["unicycle"]["case"])["phases"][-1]["axle"]["mode"].replace("_", " ")
                q = figures.gq
                s += (f"set title {q(pair.replace('_', ' ') + ' active: ' + mode)}\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
                      f"plot {q(lo)} using 'x_d_m':'y_d_m' with lines lw 4 lc rgb 'gray70' title 'reference', "
                      f"'' every ::0::0 using 'x_d_m':'y_d_m' with points pt 6 ps 2 lc rgb 'black' title {q(mark)}, "
                      f"{q(lo)} using 'x_m':'y_m' with lines lw 1.5 lc rgb '#d62728' title 'line of sight', "
                      f"{q(un)} using 'x_m':'y_m' with lines lw 1.5 lc rgb '#1f77b4' title 'unicycle'\n")
            figures.gnuplot(s + "unset multiplot", os.path.join(out_dir, f"{task}_config{cfg}"))


def readme(out_dir):
    with open(os.path.join(out_dir, "summary.md")) as f:
        block = f.read()
    replace_block(os.path.join(ROOT, "README.md"), block, BEGIN)
    with open(os.path.join(out_dir, "cases.md")) as f:
        replace_block(os.path.join(ROOT, "docs", "two-fault-control.md"), block + "\n" + f.read(), BEGIN)


if __name__ == "__main__":
    a = sys.argv[1:]
    if len(a) == 3 and a[0] == "tables":
        tables(a[1], a[2])
    elif len(a) == 3 and a[0] == "los-axis":
        los_axis_runs(a[1], a[2])
    elif len(a) == 2 and a[0] == "check":
        check(a[1])
    elif len(a) == 3 and a[0] == "figures":
        draw(a[1], a[2])
    elif len(a) == 2 and a[0] == "readme":
        readme(a[1])
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
