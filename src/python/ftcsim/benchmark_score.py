"""The fault-tolerance benchmark's figures and score (docs/python.md, "The benchmark"). Plain Python, no numpy
and no compiled module: scripts/benchmark/report.py uses it on the CLI's summaries, ftcsim.benchmark on the
module's, so the two tables agree."""
import math

# The built-in allocation methods the suite runs, in the order of the tables.
METHODS = ["pinv", "weighted_pinv", "cgi", "wls", "direct", "column_removal"]
# One row of the table: the column, its unit, and what it is.
COLUMNS = [
    ("scenario", "", "the file's name without .yaml"),
    ("method", "", "the allocation method, or the plug-in's name"),
    ("status", "", "ok, or diverged"),
    ("rms_pose_m", "m", "RMS pose error: mean displacement of the wheel contact points (docs/model.md, Metrics)"),
    ("rms_pos_m", "m", "RMS position error |e_xy|"),
    ("rms_psi_rad", "rad", "RMS heading error"),
    ("peak_qdot_rad_s", "rad/s", "largest commanded wheel speed, wheels known dead left out"),
    ("saturated_s", "s", "time at the speed limit, summed over the wheels"),
    ("detection_delay_s", "s", "mean delay from onset to detection over the detected faults (estimated health)"),
]
NAMES = [c[0] for c in COLUMNS]


def figures(scenario, method, summary):
    """The table row of one run from its summary.json (a dict), or of a diverged run (summary None)."""
    row = dict.fromkeys(NAMES, math.nan)
    row.update(scenario=scenario, method=method, status="diverged" if summary is None else summary["status"])
    if summary is None:
        return row
    rms = summary["metrics"]["rms"]
    wheels = summary["wheels"].values()
    row.update(rms_pose_m=rms["pose"], rms_pos_m=rms["pos"], rms_psi_rad=rms["psi"],
               peak_qdot_rad_s=max(w["peak_commanded_rad_s"] for w in wheels),
               saturated_s=sum(w["saturated_time_s"] for w in wheels))
    delays = [e["delay_s"] for e in summary.get("health_stage", {}).get("events", []) if e.get("detected")]
    if delays:
        row["detection_delay_s"] = sum(delays) / len(delays)
    return row


def scores(rows, reference=METHODS):
    """Per method: score = the geometric mean over the scenarios of rms_pose_m / the best rms_pose_m of the
    `reference` methods in that scenario (1 = the best built-in everywhere; below 1 beats them); worst, that
    ratio's maximum and its scenario; wins, the scenarios where the method is within 1e-9 relative of the best
    reference. A diverged run makes its ratio, and so the score, infinite."""
    best = {}
    for r in rows:
        if r["method"] in reference and r["status"] == "ok":
            best[r["scenario"]] = min(best.get(r["scenario"], math.inf), r["rms_pose_m"])
    missing = sorted({r["scenario"] for r in rows} - best.keys())
    if missing:
        raise ValueError(f"no reference method ({', '.join(reference)}) ran to the end in {', '.join(missing)}: "
                         "the ratios there are undefined")
    out = {}
    for method in dict.fromkeys(r["method"] for r in rows):
        ratios = {}
        for r in rows:
            if r["method"] == method:
                ratios[r["scenario"]] = r["rms_pose_m"] / best[r["scenario"]] if r["status"] == "ok" else math.inf
        logs = [math.log(x) for x in ratios.values()]
        worst = max(ratios, key=ratios.get)
        out[method] = {"score": math.exp(sum(logs) / len(logs)), "worst": ratios[worst], "worst_scenario": worst,
                       "wins": sum(x <= 1 + 1e-9 for x in ratios.values()), "scenarios": len(ratios)}
    return out
