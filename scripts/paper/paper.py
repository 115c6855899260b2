#!/usr/bin/env python3
"""Paper reproduction: published tables vs ftcsim's (docs/paper-reproduction.md). Standard library only.

  paper.py search {1,3,4} FTCSIM [--out DIR]   rank the assumptions of one table (default results/paper/search/)
  paper.py tables RUNS_DIR OUT_DIR             write table1-4.csv, tables.json, comparison.csv/.md, claims from
                                               RUNS_DIR/{table12,table3,table4}/runs.jsonl (+ table12 time series)
  paper.py docs RESULTS_DIR                    refresh the generated blocks of docs/paper-reproduction.md, README.md
  paper.py check COMMITTED FRESH               fail when FRESH's table files differ from COMMITTED beyond 1e-9
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from ftcsim_out import begin_marker, case_dir, read_jsonl, replace_block, shortest, write_csv, write_text  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PUBLISHED = os.path.join(ROOT, "results", "paper", "published")
PAIR_LABEL = {
    "front": "Both front wheels are active",
    "rear": "Both rear wheels are active",
    "left": "Both left side wheels are active",
    "right": "Both right side wheels are active",
    "primary_diagonal": "Both primary diagonal wheels are active",
    "secondary_diagonal": "Both secondary diagonal wheels are active",
}
ALLOC_LABEL = {"pinv": "With fault with pseudo inverse", "weighted_pinv": "With fault with weighted pseudo inverse"}
T12_COLUMNS = [f"Actuator-{w} failure {c}" for w in range(1, 5) for c in ("x_e", "y_e")]
REL_TOL = 1e-9  # two ftcsim values this close are the same value
# A cell matches when |ftcsim - published| <= half a unit of its last printed digit, or (the second count) when
# it is within MATCH_REL_TOL of the published value.
MATCH_REL_TOL = 0.10
# A relative difference is reported only where half a printed unit is at most this fraction of the value:
# 0.006 printed is 0.0055..0.0065, so a relative difference on it means little.
REL_DIFF_MIN_PRECISION = 0.05
# The steady-state claim: max |x_e|, |y_e| of the weighted runs within this band [m] counts as "about 0.0005 m".
STEADY_STATE_BAND_M = (0.00025, 0.001)
# "No steady state": pinv's final error range is at least this multiple of the weighted one.
NO_STEADY_STATE_FACTOR = 10

# What was tuned to each published cell (docs/paper-reproduction.md, "Which cells are predictions"):
# (table, row test, column test) -> (class, why); the first rule that applies wins.
CELL_CLASSES = [
    (2, lambda row: row == ALLOC_LABEL["weighted_pinv"], lambda col: col.endswith("x_e"), "inconsistent",
     "the weighted closed loop does not depend on which wheel failed, yet the printed signs differ"),
    (1, lambda row: row == ALLOC_LABEL["weighted_pinv"], lambda col: True, "fitted",
     "the initial offset e0 was solved to give these RMS values"),
    (1, lambda row: row == ALLOC_LABEL["pinv"], lambda col: True, "fitted",
     "L, d and the heading mode were searched to match these cells (paper.py search 1)"),
    (2, lambda row: row == ALLOC_LABEL["weighted_pinv"], lambda col: True, "fitted",
     "the signs of e0 were chosen to give these signs"),
    (2, lambda row: row == ALLOC_LABEL["pinv"], lambda col: True, "predicted", "nothing was tuned to Table 2"),
    (3, lambda row: True, lambda col: True, "fitted",
     "the set-point and run length were searched over all 48 cells (paper.py search 3)"),
    (4, lambda row: True, lambda col: True, "fitted",
     "the onset and LOS lookahead were searched over all 48 cells (paper.py search 4)"),
]
CLASSES = ("predicted", "fitted", "inconsistent")

# The paper's claims that tables() checks, by id; {stat} and {t} are filled in per statistic or table.
CLAIMS = {
    "weighted_same": "weighted_pinv {stat} errors are identical whichever actuator fails",
    "published_weighted_same": "the published weighted_pinv means (Table 2) are themselves identical across actuators",
    "weighted_below_pinv": "weighted_pinv RMS <= pinv RMS for every actuator (x and y)",
    "steady_state": "with weighted_pinv the steady-state error is about 0.0005 m in x and y",
    "pinv_no_steady_state": "with one fault and pinv no steady state is reached (the error still varies at the end)",
    "setpoint_above_circle": "two-fault set-point errors (Table 3) are larger than the two-fault trajectory errors (Table 4)",
    "pair_spread": "Table {t}: the spread of the two-fault results between wheel pairs (max/min of the RMS position "
                   "error over the 6 pairs)",
    "coincidences": "Table {t}: rows that the paper prints with identical values are identical in ftcsim",
}


# ---------------------------------------------------------------- published values and our cells

def published(table):
    """{(row label, column label): (value, printed text)} for table 1..4, as printed."""
    cells = {}
    with open(os.path.join(PUBLISHED, f"table{table}.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    for r in rows[1:]:
        if table in (1, 2):
            for col, text in zip(header[1:], r[1:]):
                cells[(r[0], col)] = (float(text), text)
        else:
            for col, text in zip(header[2:], r[2:]):
                cells[(f"{r[0]}|{r[1]}", col)] = (float(text), text)
    return cells


def ours_t12(runs, stat):
    cells = {}
    for r in runs:
        if r["status"] != "ok" or r["fault_count"] != 1:
            continue
        w = r["failed_wheels"][0]
        row = ALLOC_LABEL[r["allocation"]]
        cells[(row, f"Actuator-{w} failure x_e")] = r["metrics"][stat]["x"]
        cells[(row, f"Actuator-{w} failure y_e")] = r["metrics"][stat]["y"]
    return cells


def ours_two_fault(runs):
    cells = {}
    for r in runs:
        if r["status"] != "ok" or not r.get("active_pair"):
            continue
        key = f"{r['configuration']}|{PAIR_LABEL[r['active_pair']]}"
        cells[(key, "X_e_RMS")] = r["metrics"]["rms"]["x"]
        cells[(key, "Y_e_RMS")] = r["metrics"]["rms"]["y"]
    return cells


def log_objective(ours, pub):
    """Mean of ln(ours / published)^2 over the published cells (a missing or non-positive value: ln 1e-6)."""
    terms = []
    for key, (p, _) in pub.items():
        o = ours.get(key)
        ratio = (o / p) if (o is not None and o > 0 and p > 0) else 1e-6
        terms.append(math.log(ratio) ** 2)
    return sum(terms) / len(terms)


# ---------------------------------------------------------------- search

# The searches, by name: scenarios/paper/search/tableNAME.yaml, the parameters it varies; the published table is
# the name's first digit. The "wide" searches widen the grids to test whether an optimum is interior.
SEARCH_PARAMS = {
    "1": ["trajectory.heading", "robot.half_length", "robot.half_width"],
    "3": ["trajectory.target", "simulation.duration"],
    "4": ["onset_s", "controller.lookahead"],
    "1wide": ["trajectory.heading", "robot.half_length", "robot.half_width"],
    "3wide": ["trajectory.target", "simulation.duration", "robot.half_length"],
}


def search(table, ftcsim, out_dir=None):
    sweep = os.path.join(ROOT, "scenarios", "paper", "search", f"table{table}.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([ftcsim, "sweep", sweep, "-q", "--out", tmp], check=True)
        runs = read_jsonl(os.path.join(tmp, "runs.jsonl"))
    params = SEARCH_PARAMS[table]
    number = int(table[0])
    groups = {}
    for r in runs:
        key = tuple(json.dumps(r[p]) if not isinstance(r[p], str) else r[p] for p in params)
        groups.setdefault(key, []).append(r)
    if number == 1:
        pub = {k: v for k, v in published(1).items() if k[0] == ALLOC_LABEL["pinv"]}
        score = {k: log_objective(ours_t12(g, "rms"), pub) for k, g in groups.items()}
    else:
        pub = published(number)
        score = {k: log_objective(ours_two_fault(g), pub) for k, g in groups.items()}
    ranked = sorted(score.items(), key=lambda kv: (kv[1], kv[0]))
    out_dir = out_dir or os.path.join(ROOT, "results", "paper", "search")
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, f"table{table}.csv")
    write_csv(path, [[i, *k, shortest(s), shortest(math.exp(math.sqrt(s)))] for i, (k, s) in enumerate(ranked, 1)],
              header=["rank"] + params + ["mean_log_error_sq", "typical_factor"])
    best = ranked[0]
    print(f"table {table}: {len(ranked)} candidates; best {dict(zip(params, best[0]))} "
          f"mean ln^2 {best[1]:.4f} (typical factor {math.exp(math.sqrt(best[1])):.2f}) -> {path}")


# ---------------------------------------------------------------- tables, comparison, claims

def table_rows(table, ours):
    if table in (1, 2):
        rows = [["Parameters"] + T12_COLUMNS]
        for alloc in ("pinv", "weighted_pinv"):
            label = ALLOC_LABEL[alloc]
            rows.append([label] + [shortest(ours[(label, c)]) for c in T12_COLUMNS])
        return rows
    rows = [["Wheel-configuration", "Cases", "X_e_RMS", "Y_e_RMS"]]
    for cfg in (1, 2, 3, 4):
        for pair in PAIR_LABEL.values():
            key = f"{cfg}|{pair}"
            rows.append([str(cfg), pair, shortest(ours[(key, "X_e_RMS")]), shortest(ours[(key, "Y_e_RMS")])])
    return rows


def coincidences(pub):
    """Groups of published two-fault rows whose printed (X, Y) are identical."""
    by_value = {}
    rows = sorted({k[0] for k in pub})
    for row in rows:
        v = (pub[(row, "X_e_RMS")][1], pub[(row, "Y_e_RMS")][1])
        by_value.setdefault(v, []).append(row)
    return [(v, rs) for v, rs in sorted(by_value.items()) if len(rs) > 1]


def same(a, b):
    return abs(a - b) <= REL_TOL * max(abs(a), abs(b))


def steady_stats(ts_path, window_begin_s):
    """Max |e_x|, |e_y| and the range of e_pos over t >= window_begin_s, from a timeseries.csv."""
    mx = my = 0.0
    lo, hi = math.inf, -math.inf
    with open(ts_path, newline="") as f:
        for r in csv.DictReader(f):
            if float(r["t_s"]) + 1e-9 < window_begin_s:
                continue
            mx = max(mx, abs(float(r["e_x_m"])))
            my = max(my, abs(float(r["e_y_m"])))
            p = float(r["e_pos_m"])
            lo, hi = min(lo, p), max(hi, p)
    return mx, my, lo, hi


def cell_class(t, row, col):
    """(class, why) of a published cell: the first rule of CELL_CLASSES that applies."""
    for table, row_test, col_test, cls, why in CELL_CLASSES:
        if table == t and row_test(row) and col_test(col):
            return cls, why
    raise ValueError(f"table {t}: no class for {row} / {col}")


def half_unit(text):
    """Half a unit of the last printed digit: 0.006 -> 0.0005."""
    return 0.5 * 10.0 ** -(len(text.split(".")[1]) if "." in text else 0)


def compare_cell(p, text, o):
    hu = half_unit(text)
    diff = abs(o - p)
    return {"abs_diff": diff, "half_unit": hu, "match_print": diff <= hu * (1 + 1e-12),
            "match_rel": diff <= MATCH_REL_TOL * abs(p),
            "rel_diff": diff / abs(p) if hu <= REL_DIFF_MIN_PRECISION * abs(p) else None,
            "log_ratio": math.log(o / p) if o * p > 0 else None}


def class_summary(cells):
    """Counts and log-ratio statistics of a list of compared cells."""
    logs = [c["log_ratio"] for c in cells if c["log_ratio"] is not None]
    rms = math.sqrt(sum(v * v for v in logs) / len(logs)) if logs else None
    return {"cells": len(cells), "match_half_unit": sum(c["match_print"] for c in cells),
            "match_rel_10_percent": sum(c["match_rel"] for c in cells),
            "mean_log_ratio": statistics.mean(logs) if logs else None, "rms_log_ratio": rms,
            "typical_factor": math.exp(rms) if rms is not None else None,
            "sign_differs": sum(c["log_ratio"] is None for c in cells)}


def verdict(c):
    """The one word a claim's result is printed as."""
    if c["holds"] is None:
        return "reported"
    if c.get("by_construction"):
        return "holds, by construction" if c["holds"] else "fails"
    return "holds" if c["holds"] else "fails"


def inconsistencies(pubs):
    """The paper's internal contradictions, each with its argument, as (title, argument) pairs."""
    out = []
    w2 = [pubs[2][(ALLOC_LABEL["weighted_pinv"], f"Actuator-{w} failure x_e")][1] for w in range(1, 5)]
    out.append(("Table 2: the weighted means differ in sign across actuators",
                f"x_e = {', '.join(w2)} for actuators 1-4. With the weighted pseudo-inverse, B H (B H)^+ = I (eq. 15), "
                "so the closed loop, and with it every error statistic, does not depend on which wheel failed; "
                "Table 1's weighted row is indeed identical across actuators. No model can give these four values."))
    c3 = {tuple(rows) for _, rows in coincidences(pubs[3])}
    c4 = {tuple(rows) for _, rows in coincidences(pubs[4])}
    short = lambda rows: " = ".join(f"cfg {r.split('|')[0]} {r.split('|')[1].replace('Both ', '').replace(' wheels are active', '')}"
                                    for r in rows)
    only3, only4 = sorted(c3 - c4), sorted(c4 - c3)
    out.append(("Tables 3 and 4 repeat different rows",
                "Rows printed with identical values in the set-point task only: " + "; ".join(map(short, only3)) +
                ". In the circle task only: " + "; ".join(map(short, only4)) + ". A repeat caused by the platform, "
                "identical kinematics after the fault, would give identical errors in any task, so it would appear "
                "in both tables; these cannot all come from the platform."))
    f = (pubs[3][("3|Both front wheels are active", "X_e_RMS")], pubs[3][("3|Both front wheels are active", "Y_e_RMS")])
    l = (pubs[3][("3|Both left side wheels are active", "X_e_RMS")], pubs[3][("3|Both left side wheels are active", "Y_e_RMS")])
    rr = (pubs[3][("3|Both rear wheels are active", "X_e_RMS")], pubs[3][("3|Both rear wheels are active", "Y_e_RMS")])
    ri = (pubs[3][("3|Both right side wheels are active", "X_e_RMS")], pubs[3][("3|Both right side wheels are active", "Y_e_RMS")])
    out.append(("Table 3, configuration 3: the left row is the front row with X and Y swapped, but rear and right are not",
                f"front (X, Y) = ({f[0][1]}, {f[1][1]}), left = ({l[0][1]}, {l[1][1]}); rear = ({rr[0][1]}, {rr[1][1]}), "
                f"right = ({ri[0][1]}, {ri[1][1]}). Swapping X and Y is a mirror in the diagonal; on a platform it takes "
                "the front pair to the left pair and the rear pair to the right pair together, so if it explained the "
                "first equality it would give the second."))
    out.append(("Eq. (10) and the text disagree on lambda = 0",
                "Eq. (10) requires 0 < lambda <= 1, while the text uses lambda = 0 for a non-functional actuator."))
    out.append(("Section 5.3.1 names a configuration that does not exist",
                "It refers to \"wheel configuration 6\" (Fig. 5), but only four configurations are defined."))
    out.append(("Section 5.2's \"about 0.8 per cent\" has no base we can identify",
                "0.008 m RMS of y over the 13 m path is 0.06 %."))
    return out


def tables(runs_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    t12 = read_jsonl(os.path.join(runs_dir, "table12", "runs.jsonl"))
    t3 = read_jsonl(os.path.join(runs_dir, "table3", "runs.jsonl"))
    t4 = read_jsonl(os.path.join(runs_dir, "table4", "runs.jsonl"))
    ours = {1: ours_t12(t12, "rms"), 2: ours_t12(t12, "mean"), 3: ours_two_fault(t3), 4: ours_two_fault(t4)}
    pubs = {t: published(t) for t in (1, 2, 3, 4)}
    doc = {"tables": {}, "comparison": {}, "claims": [], "inconsistencies": []}
    opt = lambda v: "" if v is None else shortest(v)

    comp_rows = [["table", "row", "column", "class", "published", "ftcsim", "abs_diff", "half_unit", "match_half_unit",
                  "match_rel_10_percent", "rel_diff", "log_ratio"]]
    summary = []
    everything = []
    for t in (1, 2, 3, 4):
        rows = table_rows(t, ours[t])
        write_csv(os.path.join(out_dir, f"table{t}.csv"), rows)
        doc["tables"][f"table{t}"] = [dict(zip(rows[0], r)) for r in rows[1:]]
        cells = []
        for (row, col), (p, text) in pubs[t].items():
            o = ours[t][(row, col)]
            cls, why = cell_class(t, row, col)
            c = {"row": row, "column": col, "class": cls, "why": why, "published": p, "printed": text, "ftcsim": o,
                 **compare_cell(p, text, o)}
            cells.append(c)
            comp_rows.append([str(t), row, col, cls, text, shortest(o), shortest(c["abs_diff"]), shortest(c["half_unit"]),
                              "yes" if c["match_print"] else "no", "yes" if c["match_rel"] else "no",
                              opt(c["rel_diff"]), opt(c["log_ratio"])])
        everything += [(t, c) for c in cells]
        s = {"table": t, "all": class_summary(cells),
             **{cls: class_summary([c for c in cells if c["class"] == cls]) for cls in CLASSES}}
        summary.append(s)
        doc["comparison"][f"table{t}"] = {"summary": s, "cells": cells}
    totals = {cls: class_summary([c for _, c in everything if c["class"] == cls]) for cls in CLASSES}
    doc["comparison"]["totals"] = totals
    write_csv(os.path.join(out_dir, "comparison.csv"), comp_rows)

    claims = []

    def claim(key, holds, detail, by_construction=False, **fill):
        claims.append({"claim": CLAIMS[key].format(**fill), "holds": holds if holds is None else bool(holds), "detail": detail,
                       "by_construction": by_construction})

    # 1. weighted errors identical whichever actuator fails
    for stat, t in (("rms", 1), ("mean", 2)):
        vals = {c: [ours[t][(ALLOC_LABEL["weighted_pinv"], f"Actuator-{w} failure {c}_e")] for w in range(1, 5)]
                for c in ("x", "y")}
        spread = max((max(v) - min(v)) / max(abs(x) for x in v) for v in vals.values())
        claim("weighted_same", spread <= REL_TOL,
              f"largest relative spread over the 4 actuators: {spread:.3g} (x {shortest(vals['x'][0])} m, "
              f"y {shortest(vals['y'][0])} m)", stat=stat)
    pub_w2 = [pubs[2][(ALLOC_LABEL['weighted_pinv'], c)][1] for c in T12_COLUMNS]
    claim("published_weighted_same",
          len(set(pub_w2[0::2])) == 1 and len(set(pub_w2[1::2])) == 1,
          "published x_e: " + ", ".join(pub_w2[0::2]) + "; y_e: " + ", ".join(pub_w2[1::2]) +
          " (the weighted dynamics do not depend on which wheel failed, so differing signs are an inconsistency)")
    # 2. weighted <= pinv for every actuator
    worse = [(w, c) for w in range(1, 5) for c in ("x", "y")
             if ours[1][(ALLOC_LABEL["weighted_pinv"], f"Actuator-{w} failure {c}_e")] >
             ours[1][(ALLOC_LABEL["pinv"], f"Actuator-{w} failure {c}_e")]]
    ratios = [ours[1][(ALLOC_LABEL["pinv"], c)] / ours[1][(ALLOC_LABEL["weighted_pinv"], c)] for c in T12_COLUMNS]
    claim("weighted_below_pinv", not worse,
          f"{8 - len(worse)} of 8 cells hold; pinv / weighted ratio {min(ratios):.2f} .. {max(ratios):.2f}")
    # 3. steady state (time series of the table 1 runs)
    ts = {}
    for r in t12:
        d = case_dir(os.path.join(runs_dir, "table12"), r["case"])
        with open(os.path.join(d, "summary.json")) as f:
            begin = json.load(f)["steady_window_begin_s"]
        ts[(r["allocation"], r["failed_wheels"][0])] = steady_stats(os.path.join(d, "timeseries.csv"), begin)
    w_max = max(max(ts[("weighted_pinv", w)][:2]) for w in range(1, 5))
    claim("steady_state",
          STEADY_STATE_BAND_M[0] <= w_max <= STEADY_STATE_BAND_M[1],
          f"max |x_e|, |y_e| over the last 10 % of the run: {w_max:.6f} m (all four actuators); dt = 0.1 s was "
          "chosen to give this Euler lag, so it is no test of the model", by_construction=True)
    p_var = [ts[("pinv", w)][3] - ts[("pinv", w)][2] for w in range(1, 5)]
    w_var = [ts[("weighted_pinv", w)][3] - ts[("weighted_pinv", w)][2] for w in range(1, 5)]
    claim("pinv_no_steady_state",
          min(p_var) > NO_STEADY_STATE_FACTOR * max(w_var),
          f"range of the position error over the last 10 %: pinv {min(p_var):.4f} .. {max(p_var):.4f} m, "
          f"weighted_pinv {min(w_var):.2e} .. {max(w_var):.2e} m")
    # 4. set-point errors larger than trajectory errors
    keys3 = sorted(ours[3])
    larger = sum(ours[3][k] > ours[4][k] for k in keys3)
    claim("setpoint_above_circle",
          larger == len(keys3), f"{larger} of {len(keys3)} cells (configuration, pair, component) hold; "
          f"published: {sum(pubs[3][k][0] > pubs[4][k][0] for k in keys3)} of {len(keys3)}")
    # 5. spread between wheel pairs
    for t in (3, 4):
        parts = []
        for cfg in (1, 2, 3, 4):
            def pos(cells, pair):
                return math.hypot(cells[(f"{cfg}|{pair}", "X_e_RMS")], cells[(f"{cfg}|{pair}", "Y_e_RMS")])
            o = [pos(ours[t], p) for p in PAIR_LABEL.values()]
            p = [pos({k: v[0] for k, v in pubs[t].items()}, q) for q in PAIR_LABEL.values()]
            parts.append(f"configuration {cfg}: ftcsim {max(o) / min(o):.2f}x, published {max(p) / min(p):.2f}x")
        claim("pair_spread", None, "; ".join(parts), t=t)
    # 6. published coincidences
    for t in (3, 4):
        groups = coincidences(pubs[t])
        reproduced = 0
        lines = []
        for v, rows in groups:
            ok = all(same(ours[t][(rows[0], c)], ours[t][(r, c)]) for r in rows[1:] for c in ("X_e_RMS", "Y_e_RMS"))
            reproduced += ok
            names = " = ".join(f"cfg {r.split('|')[0]} {r.split('|')[1].replace('Both ', '').replace(' wheels are active', '')}"
                               for r in rows)
            lines.append(f"{names} ({v[0]}/{v[1]}): {'reproduced' if ok else 'not reproduced'}")
        claim("coincidences", reproduced == len(groups),
              f"{reproduced} of {len(groups)} coincidences reproduced: " + "; ".join(lines), t=t)
    doc["claims"] = claims
    doc["inconsistencies"] = [{"title": a, "argument": b} for a, b in inconsistencies(pubs)]

    write_text(os.path.join(out_dir, "tables.json"), json.dumps(doc, indent=1) + "\n")

    md = ["# Paper reproduction: ftcsim vs the published Tables 1-4", "",
          "Generated by `scripts/reproduce-paper.sh`; do not edit. Assumptions: docs/paper-reproduction.md.", "",
          "## Summary", ""] + summary_lines(doc) + [
          "", "## The paper's claims, checked on these results", "", "| claim | verdict | numbers |", "|---|---|---|"]
    for c in claims:
        md.append(f"| {c['claim']} | {verdict(c)} | {c['detail']} |")
    md += ["", "## Where the paper contradicts itself", ""] + inconsistency_lines(doc)
    md += ["", "## Every cell", "",
           "| table | row | column | class | published | ftcsim | within half a unit | within 10 % | rel. diff | ln(ftcsim/published) |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in comp_rows[1:]:
        rel = f"{float(r[10]):.1%}" if r[10] else "at print precision"
        lr = f"{float(r[11]):+.3f}" if r[11] else "sign differs"
        md.append(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]} | {float(r[5]):.4g} | {r[8]} | {r[9]} | {rel} | {lr} |")
    write_text(os.path.join(out_dir, "comparison.md"), "\n".join(md) + "\n")
    for s in summary:
        a = s["all"]
        print(f"table {s['table']}: " + ", ".join(f"{cls} {s[cls]['cells']}" for cls in CLASSES) +
              f"; {a['match_half_unit']}/{a['cells']} within half a printed unit, typical factor {fmt_factor(a)}")
    t = totals["predicted"]
    print(f"predicted cells: {t['cells']}, {t['match_half_unit']} within half a printed unit, "
          f"{t['match_rel_10_percent']} within 10 %, typical factor {fmt_factor(t)}")
    for c in claims:
        print(f"{verdict(c)}: {c['claim']}")


def fmt_factor(s):
    return "–" if s["typical_factor"] is None else f"{s['typical_factor']:.2f}"


def fmt_log(v):
    return "–" if v is None else f"{v:+.2f}"


def summary_lines(doc, classes=CLASSES):
    """The per-table, per-class summary as Markdown table lines, then the totals."""
    lines = ["| table | class | cells | within half a printed unit | within 10 % | mean ln(ftcsim/published) | "
             "typical factor exp(rms ln) | sign differs |", "|---|---|---|---|---|---|---|---|"]
    for t in (1, 2, 3, 4):
        s = doc["comparison"][f"table{t}"]["summary"]
        for cls in classes:
            c = s[cls]
            if c["cells"]:
                lines.append(f"| {t} | {cls} | {c['cells']} | {c['match_half_unit']} | {c['match_rel_10_percent']} | "
                             f"{fmt_log(c['mean_log_ratio'])} | {fmt_factor(c)} | {c['sign_differs']} |")
    for cls in classes:
        c = doc["comparison"]["totals"][cls]
        lines.append(f"| all | {cls} | {c['cells']} | {c['match_half_unit']} | {c['match_rel_10_percent']} | "
                     f"{fmt_log(c['mean_log_ratio'])} | {fmt_factor(c)} | {c['sign_differs']} |")
    return lines


def inconsistency_lines(doc):
    return [f"{i}. **{x['title']}.** {x['argument']}" for i, x in enumerate(doc["inconsistencies"], 1)]


# ---------------------------------------------------------------- docs blocks

BEGIN = begin_marker("scripts/reproduce-paper.sh")


def docs(results_dir):
    """Replaces the generated blocks of docs/paper-reproduction.md and README.md with the current figures."""
    with open(os.path.join(results_dir, "tables.json")) as f:
        doc = json.load(f)
    claims = ["| claim | verdict |", "|---|---|"] + [f"| {c['claim']} | {verdict(c)} |" for c in doc["claims"]]
    full_claims = ["| claim | verdict | numbers |", "|---|---|---|"] + [
        f"| {c['claim']} | {verdict(c)} | {c['detail']} |" for c in doc["claims"]]
    t = doc["comparison"]["totals"]
    counts = (f"Of the {sum(t[c]['cells'] for c in CLASSES)} published cells, {t['predicted']['cells']} are predictions "
              f"(nothing was tuned to them), {t['fitted']['cells']} were fitted, and for {t['inconsistent']['cells']} the "
              "paper's own values contradict each other (docs/paper-reproduction.md, \"Which cells are predictions\").")
    targets = {
        os.path.join(ROOT, "docs", "paper-reproduction.md"): [counts, ""] + summary_lines(doc) + [""] + full_claims +
        ["", "The paper's contradictions, with the argument for each:", ""] + inconsistency_lines(doc),
        os.path.join(ROOT, "README.md"): [counts + " The predicted cells:", ""] + summary_lines(doc, ("predicted",)) +
        [""] + claims,
    }
    for path, lines in targets.items():
        replace_block(path, "\n".join(lines) + "\n", BEGIN)


# ---------------------------------------------------------------- regression check

def check(committed, fresh):
    bad = []
    for name in ("table1.csv", "table2.csv", "table3.csv", "table4.csv", "comparison.csv"):
        with open(os.path.join(committed, name), newline="") as f:
            a = list(csv.reader(f))
        with open(os.path.join(fresh, name), newline="") as f:
            b = list(csv.reader(f))
        if len(a) != len(b):
            bad.append(f"{name}: {len(a)} rows committed, {len(b)} regenerated")
            continue
        for i, (ra, rb) in enumerate(zip(a, b)):
            for j, (x, y) in enumerate(zip(ra, rb)):
                try:
                    fx, fy = float(x), float(y)
                    if not abs(fx - fy) <= REL_TOL * max(abs(fx), abs(fy), 1e-300):
                        bad.append(f"{name}:{i + 1}:{j + 1}: committed {x}, regenerated {y}")
                except ValueError:
                    if x != y:
                        bad.append(f"{name}:{i + 1}:{j + 1}: committed '{x}', regenerated '{y}'")
    if bad:
        print("results/paper differs from a fresh regeneration (run scripts/reproduce-paper.sh and commit):")
        print("\n".join(bad[:40]))
        sys.exit(1)
    print("results/paper matches a fresh regeneration within 1e-9")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], epilog=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    p = sub.add_parser("search", help="rank the assumptions of one table")
    p.add_argument("table", choices=sorted(SEARCH_PARAMS))
    p.add_argument("ftcsim", help="the ftcsim binary")
    p.add_argument("--out", help="directory for tableN.csv (default results/paper/search)")
    p = sub.add_parser("tables", help="tables, comparison and claims from a runs directory")
    p.add_argument("runs_dir")
    p.add_argument("out_dir")
    p = sub.add_parser("docs", help="refresh the generated blocks of the docs and README")
    p.add_argument("results_dir")
    p = sub.add_parser("check", help="compare regenerated tables with the committed ones")
    p.add_argument("committed")
    p.add_argument("fresh")
    a = ap.parse_args()
    if a.command == "search":
        search(a.table, a.ftcsim, a.out)
    elif a.command == "tables":
        tables(a.runs_dir, a.out_dir)
    elif a.command == "docs":
        docs(a.results_dir)
    else:
        check(a.committed, a.fresh)


if __name__ == "__main__":
    main()
