#!/usr/bin/env python3
"""Tables of the allocation-under-limits sweep (docs/allocation.md). Standard library only.

  table.py RUNS_DIR OUT_DIR    write OUT_DIR/table.md and OUT_DIR/table.csv from RUNS_DIR/runs.jsonl
  table.py readme OUT_DIR      refresh the generated block of README.md from OUT_DIR/table.md
  table.py check RUNS_DIR      fail unless every case ran and no delivered speed exceeds its limit
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from ftcsim_out import WHEELS, begin_marker, read_jsonl, replace_block, write_csv, write_text  # noqa: E402

METHODS = [("pinv", "none"), ("pinv", "scale"), ("weighted_pinv", "none"), ("weighted_pinv", "scale"),
           ("cgi", None), ("wls", None), ("direct", None)]
BEGIN = begin_marker("scripts/limits/table.py")


def method_label(alloc, desat):
    return alloc if desat in (None, "none") else f"{alloc}+{desat}"


def fault_label(r):
    if r["fault_count"] == 0:
        return "none"
    if r["active_pair"]:
        return f"{r['active_pair']} active"
    return "wheel " + ";".join(str(w) for w in r["failed_wheels"])


def limit_of(r):
    v = r["robot.max_wheel_speed"]
    return None if v == "unlimited" else float(v)


def sat_total(r):
    return sum(r["wheels"][w]["saturated_time_s"] for w in WHEELS)


def tables(runs_dir, out_dir):
    runs = read_jsonl(os.path.join(runs_dir, "runs.jsonl"))
    bad = [r for r in runs if r["status"] != "ok"]
    if bad:
        sys.exit(f"error: {len(bad)} case(s) did not run; first: case {bad[0]['case']}: {bad[0]['error']}")
    limits = []
    faults = []
    for r in runs:
        if limit_of(r) not in limits:
            limits.append(limit_of(r))
        if fault_label(r) not in faults:
            faults.append(fault_label(r))
    cell = {}
    for r in runs:
        cell[(limit_of(r), fault_label(r), method_label(r["allocation"], r["desaturation"]))] = r
    labels = [method_label(a, d) for a, d in METHODS]
    os.makedirs(out_dir, exist_ok=True)
    rows = []
    for lim in limits:
        for fl in faults:
            for m in labels:
                r = cell[(lim, fl, m)]
                rows.append(["unlimited" if lim is None else repr(lim), fl, m, repr(r["metrics"]["rms"]["pos"]),
                             repr(r["metrics"]["steady_state"]["pos"]), repr(sat_total(r)),
                             repr(max(r["peak_wheel_speed_rad_s"].values())), repr(r["twist_shortfall"]["rms"]),
                             repr(r["allocator"]["wls_mean_iterations"]), r["allocator"]["fallbacks"]])
    write_csv(os.path.join(out_dir, "table.csv"), rows,
              header=["max_wheel_speed_rad_s", "faults", "method", "rms_pos_m", "steady_state_pos_m",
                      "saturated_time_total_s", "peak_commanded_rad_s", "twist_shortfall_rms", "wls_mean_iterations",
                      "allocation_fallbacks"])
    md = []
    for lim in limits:
        if lim is None:
            md.append("**No limit.** RMS position error [m], and the largest commanded wheel speed [rad/s] in brackets (of the "
                      "wheels the controller is not told are dead: what pinv keeps sending a dead wheel is left out). "
                      "Without limits every limit-aware method is weighted_pinv, and scale changes nothing.\n")
        else:
            md.append(f"**Limit {lim:g} rad/s on every wheel.** RMS position error [m], and in brackets the time the "
                      "wheels spent at the limit [s], summed over the four wheels (a wheel the controller is told is dead never counts).\n")
        md.append("| faults | " + " | ".join(labels) + " |")
        md.append("|---|" + "---|" * len(labels))
        for fl in faults:
            row = []
            for m in labels:
                r = cell[(lim, fl, m)]
                extra = max(r["peak_wheel_speed_rad_s"].values()) if lim is None else sat_total(r)
                row.append(f"{r['metrics']['rms']['pos']:.4g} ({extra:.3g})")
            md.append(f"| {fl} | " + " | ".join(row) + " |")
        md.append("")
    write_text(os.path.join(out_dir, "table.md"), "\n".join(md))


def readme(out_dir):
    with open(os.path.join(out_dir, "table.md")) as f:
        block = f.read()
    replace_block(os.path.join(ROOT, "README.md"), block, BEGIN)


def check(runs_dir):
    runs = read_jsonl(os.path.join(runs_dir, "runs.jsonl"))
    problems = []
    for r in runs:
        if r["status"] != "ok":
            problems.append(f"case {r['case']}: status {r['status']}: {r['error']}")
            continue
        lim = limit_of(r)
        if lim is None:
            continue
        for w in WHEELS:
            if r["wheels"][w]["peak_delivered_rad_s"] > lim:
                problems.append(f"case {r['case']}: {w} delivered {r['wheels'][w]['peak_delivered_rad_s']!r} > {lim} rad/s")
    limited = sum(1 for r in runs if limit_of(r) is not None)
    print(f"{len(runs)} cases, {limited} with limits: {len(problems)} problem(s)")
    for p in problems[:20]:
        print("  " + p)
    sys.exit(1 if problems or limited == 0 else 0)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "readme":
        readme(sys.argv[2])
    elif len(sys.argv) == 3 and sys.argv[1] == "check":
        check(sys.argv[2])
    elif len(sys.argv) == 3:
        tables(sys.argv[1], sys.argv[2])
    else:
        sys.exit(__doc__)
