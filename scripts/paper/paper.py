#!/usr/bin/env python3
"""Paper reproduction: published tables vs ftcsim's (docs/paper-reproduction.md). Standard library only.

  paper.py search {1,3,4} FTCSIM       rank the assumptions of one table (writes results/paper/search/)
  paper.py tables RUNS_DIR OUT_DIR     write table1-4.csv, tables.json, comparison.csv/.md, claims from
                                       RUNS_DIR/{table12,table3,table4}/runs.jsonl (+ table12 time series)
  paper.py docs RESULTS_DIR            refresh the generated blocks of docs/paper-reproduction.md and README.md
  paper.py check COMMITTED FRESH       fail when FRESH's table files differ from COMMITTED beyond 1e-9
"""
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from ftcsim_names import case_dir  # noqa: E402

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
REL_TOL = 1e-9


def num(x):
    """Shortest text that reads back as the same float (as ftcsim writes)."""
    return repr(float(x))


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


def load_runs(path):
    """The rows of a sweep's runs.jsonl, one JSON object per line."""
    with open(path) as f:
        return [json.loads(line) for line in f]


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

SEARCH_PARAMS = {
    1: ["trajectory.heading", "robot.half_length", "robot.half_width"],
    3: ["trajectory.target", "simulation.duration"],
    4: ["onset_s", "controller.lookahead"],
}


def search(table, ftcsim):
    sweep = os.path.join(ROOT, "scenarios", "paper", "search", f"table{table}.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([ftcsim, "sweep", sweep, "-q", "--out", tmp], check=True)
        runs = load_runs(os.path.join(tmp, "runs.jsonl"))
    params = SEARCH_PARAMS[table]
    groups = {}
    for r in runs:
        key = tuple(json.dumps(r[p]) if not isinstance(r[p], str) else r[p] for p in params)
        groups.setdefault(key, []).append(r)
    if table == 1:
        pub = {k: v for k, v in published(1).items() if k[0] == ALLOC_LABEL["pinv"]}
        score = {k: log_objective(ours_t12(g, "rms"), pub) for k, g in groups.items()}
    else:
        pub = published(table)
        score = {k: log_objective(ours_two_fault(g), pub) for k, g in groups.items()}
    ranked = sorted(score.items(), key=lambda kv: (kv[1], kv[0]))
    out_dir = os.path.join(ROOT, "results", "paper", "search")
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, f"table{table}.csv")
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["rank"] + params + ["mean_log_error_sq", "typical_factor"])
        for i, (k, s) in enumerate(ranked, 1):
            w.writerow([i, *k, num(s), num(math.exp(math.sqrt(s)))])
    os.replace(path + ".tmp", path)
    best = ranked[0]
    print(f"table {table}: {len(ranked)} candidates; best {dict(zip(params, best[0]))} "
          f"mean ln^2 {best[1]:.4f} (typical factor {math.exp(math.sqrt(best[1])):.2f}) -> {path}")


# ---------------------------------------------------------------- tables, comparison, claims

def write_csv(path, rows):
    with open(path + ".tmp", "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)
    os.replace(path + ".tmp", path)


def write_text(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def table_rows(table, ours):
    if table in (1, 2):
        rows = [["Parameters"] + T12_COLUMNS]
        for alloc in ("pinv", "weighted_pinv"):
            label = ALLOC_LABEL[alloc]
            rows.append([label] + [num(ours[(label, c)]) for c in T12_COLUMNS])
        return rows
    rows = [["Wheel-configuration", "Cases", "X_e_RMS", "Y_e_RMS"]]
    for cfg in (1, 2, 3, 4):
        for pair in PAIR_LABEL.values():
            key = f"{cfg}|{pair}"
            rows.append([str(cfg), pair, num(ours[(key, "X_e_RMS")]), num(ours[(key, "Y_e_RMS")])])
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


def tables(runs_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    t12 = load_runs(os.path.join(runs_dir, "table12", "runs.jsonl"))
    t3 = load_runs(os.path.join(runs_dir, "table3", "runs.jsonl"))
    t4 = load_runs(os.path.join(runs_dir, "table4", "runs.jsonl"))
    ours = {1: ours_t12(t12, "rms"), 2: ours_t12(t12, "mean"), 3: ours_two_fault(t3), 4: ours_two_fault(t4)}
    pubs = {t: published(t) for t in (1, 2, 3, 4)}
    doc = {"tables": {}, "comparison": {}, "claims": []}

    comp_rows = [["table", "row", "column", "published", "ftcsim", "abs_diff", "rel_diff"]]
    summary = []
    for t in (1, 2, 3, 4):
        rows = table_rows(t, ours[t])
        write_csv(os.path.join(out_dir, f"table{t}.csv"), rows)
        doc["tables"][f"table{t}"] = [dict(zip(rows[0], r)) for r in rows[1:]]
        rels = []
        cells = []
        for (row, col), (p, text) in pubs[t].items():
            o = ours[t][(row, col)]
            rel = abs(o - p) / abs(p)
            rels.append(rel)
            comp_rows.append([str(t), row, col, text, num(o), num(abs(o - p)), num(rel)])
            cells.append({"row": row, "column": col, "published": p, "ftcsim": o, "rel_diff": rel})
        s = {"table": t, "cells": len(rels), "median_rel_diff": statistics.median(rels), "worst_rel_diff": max(rels),
             "within_10_percent": sum(r <= 0.10 for r in rels), "within_50_percent": sum(r <= 0.50 for r in rels)}
        summary.append(s)
        doc["comparison"][f"table{t}"] = {"summary": s, "cells": cells}
    write_csv(os.path.join(out_dir, "comparison.csv"), comp_rows)

    claims = []

    def claim(name, holds, detail):
        claims.append({"claim": name, "holds": holds if holds is None else bool(holds), "detail": detail})

    # 1. weighted errors identical whichever actuator fails
    for stat, t in (("rms", 1), ("mean", 2)):
        vals = {c: [ours[t][(ALLOC_LABEL["weighted_pinv"], f"Actuator-{w} failure {c}_e")] for w in range(1, 5)]
                for c in ("x", "y")}
        spread = max((max(v) - min(v)) / max(abs(x) for x in v) for v in vals.values())
        claim(f"weighted_pinv {stat} errors are identical whichever actuator fails", spread <= REL_TOL,
              f"largest relative spread over the 4 actuators: {spread:.3g} (x {num(vals['x'][0])} m, "
              f"y {num(vals['y'][0])} m)")
    pub_w2 = [pubs[2][(ALLOC_LABEL['weighted_pinv'], c)][1] for c in T12_COLUMNS]
    claim("the published weighted_pinv means (Table 2) are themselves identical across actuators",
          len(set(pub_w2[0::2])) == 1 and len(set(pub_w2[1::2])) == 1,
          "published x_e: " + ", ".join(pub_w2[0::2]) + "; y_e: " + ", ".join(pub_w2[1::2]) +
          " (the weighted dynamics do not depend on which wheel failed, so differing signs are an inconsistency)")
    # 2. weighted <= pinv for every actuator
    worse = [(w, c) for w in range(1, 5) for c in ("x", "y")
             if ours[1][(ALLOC_LABEL["weighted_pinv"], f"Actuator-{w} failure {c}_e")] >
             ours[1][(ALLOC_LABEL["pinv"], f"Actuator-{w} failure {c}_e")]]
    ratios = [ours[1][(ALLOC_LABEL["pinv"], c)] / ours[1][(ALLOC_LABEL["weighted_pinv"], c)] for c in T12_COLUMNS]
    claim("weighted_pinv RMS <= pinv RMS for every actuator (x and y)", not worse,
          f"{8 - len(worse)} of 8 cells hold; pinv / weighted ratio {min(ratios):.2f} .. {max(ratios):.2f}")
    # 3. steady state (time series of the table 1 runs)
    ts = {}
    for r in t12:
        d = case_dir(os.path.join(runs_dir, "table12"), r["case"])
        with open(os.path.join(d, "summary.json")) as f:
            begin = json.load(f)["steady_window_begin_s"]
        ts[(r["allocation"], r["failed_wheels"][0])] = steady_stats(os.path.join(d, "timeseries.csv"), begin)
    w_max = max(max(ts[("weighted_pinv", w)][:2]) for w in range(1, 5))
    claim("with weighted_pinv the steady-state error is about 0.0005 m in x and y",
          0.00025 <= w_max <= 0.001,
          f"max |x_e|, |y_e| over the last 10 % of the run: {w_max:.6f} m (all four actuators)")
    p_var = [ts[("pinv", w)][3] - ts[("pinv", w)][2] for w in range(1, 5)]
    w_var = [ts[("weighted_pinv", w)][3] - ts[("weighted_pinv", w)][2] for w in range(1, 5)]
    claim("with one fault and pinv no steady state is reached (the error still varies at the end)",
          min(p_var) > 10 * max(w_var),
          f"range of the position error over the last 10 %: pinv {min(p_var):.4f} .. {max(p_var):.4f} m, "
          f"weighted_pinv {min(w_var):.2e} .. {max(w_var):.2e} m")
    # 4. set-point errors larger than trajectory errors
    keys3 = sorted(ours[3])
    larger = sum(ours[3][k] > ours[4][k] for k in keys3)
    claim("two-fault set-point errors (Table 3) are larger than the two-fault trajectory errors (Table 4)",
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
        claim(f"Table {t}: the spread of the two-fault results between wheel pairs (max/min of the RMS position "
              "error over the 6 pairs)", None, "; ".join(parts))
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
        claim(f"Table {t}: rows that the paper prints with identical values are identical in ftcsim",
              reproduced == len(groups), f"{reproduced} of {len(groups)} coincidences reproduced: " + "; ".join(lines))
    doc["claims"] = claims

    write_text(os.path.join(out_dir, "tables.json"), json.dumps(doc, indent=1) + "\n")

    md = ["# Paper reproduction: ftcsim vs the published Tables 1-4", "",
          "Generated by `scripts/reproduce-paper.sh`; do not edit. Assumptions: docs/paper-reproduction.md.", "",
          "## Summary", "",
          "| table | cells | median rel. diff | worst rel. diff | within 10 % | within 50 % |",
          "|---|---|---|---|---|---|"]
    for s in summary:
        md.append(f"| {s['table']} | {s['cells']} | {s['median_rel_diff']:.1%} | {s['worst_rel_diff']:.1%} | "
                  f"{s['within_10_percent']} | {s['within_50_percent']} |")
    md += ["", "## The paper's claims, checked on these results", "", "| claim | holds | numbers |", "|---|---|---|"]
    for c in claims:
        verdict = "reported" if c["holds"] is None else "holds" if c["holds"] else "fails"
        md.append(f"| {c['claim']} | {verdict} | {c['detail']} |")
    md += ["", "## Every cell", "", "| table | row | column | published | ftcsim | rel. diff |", "|---|---|---|---|---|---|"]
    for r in comp_rows[1:]:
        md.append(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {float(r[4]):.4g} | {float(r[6]):.1%} |")
    write_text(os.path.join(out_dir, "comparison.md"), "\n".join(md) + "\n")
    for s in summary:
        print(f"table {s['table']}: median rel. diff {s['median_rel_diff']:.1%}, worst {s['worst_rel_diff']:.1%}, "
              f"{s['within_10_percent']}/{s['cells']} within 10 %, {s['within_50_percent']}/{s['cells']} within 50 %")
    for c in claims:
        print(f"{'reported' if c['holds'] is None else 'holds' if c['holds'] else 'FAILS'}: {c['claim']}")


# ---------------------------------------------------------------- docs blocks

BEGIN, END = "<!-- BEGIN GENERATED: scripts/reproduce-paper.sh -->", "<!-- END GENERATED -->"


def docs(results_dir):
    """Replaces the generated blocks of docs/paper-reproduction.md and README.md with the current figures."""
    with open(os.path.join(results_dir, "tables.json")) as f:
        doc = json.load(f)
    rows = ["| table | cells | median rel. diff | worst rel. diff | within 10 % | within 50 % |", "|---|---|---|---|---|---|"]
    for t in (1, 2, 3, 4):
        s = doc["comparison"][f"table{t}"]["summary"]
        rows.append(f"| {t} | {s['cells']} | {s['median_rel_diff']:.1%} | {s['worst_rel_diff']:.1%} | "
                    f"{s['within_10_percent']} | {s['within_50_percent']} |")
    claims = ["| claim | verdict |", "|---|---|"]
    for c in doc["claims"]:
        claims.append(f"| {c['claim']} | {'reported' if c['holds'] is None else 'holds' if c['holds'] else 'fails'} |")
    targets = {
        os.path.join(ROOT, "docs", "paper-reproduction.md"): rows + [""] + ["| claim | verdict | numbers |", "|---|---|---|"] +
        [f"| {c['claim']} | {'reported' if c['holds'] is None else 'holds' if c['holds'] else 'fails'} | {c['detail']} |"
         for c in doc["claims"]],
        os.path.join(ROOT, "README.md"): rows + [""] + claims,
    }
    for path, lines in targets.items():
        with open(path) as f:
            text = f.read()
        a, b = text.index(BEGIN), text.index(END)
        write_text(path, text[:a + len(BEGIN)] + "\n" + "\n".join(lines) + "\n" + text[b:])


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


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "search":
        search(int(sys.argv[2]), sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "tables":
        tables(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 3 and sys.argv[1] == "docs":
        docs(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "check":
        check(sys.argv[2], sys.argv[3])
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
