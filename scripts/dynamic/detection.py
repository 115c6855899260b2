#!/usr/bin/env python3
"""Detection in a world that slips (docs/fdi.md, "On the dynamic plant"). Standard library only.

  detection.py tables RUNS_DIR OUT_DIR   detection.csv, weak.csv and detection.md from RUNS_DIR/{healthy,dead,weak}
                                         (scenarios/sweeps/dynamic_fdi_*.yaml) and RUNS_DIR/load_<mass>/ (a healthy
                                         run with its time series per load, for the harmless point)
  detection.py check OUT_DIR [SEEDS]     fail unless the promised numbers hold (scaled to SEEDS seeds)
  detection.py readme OUT_DIR            refresh the generated block of docs/fdi.md
"""
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts", "common"))
from ftcsim_out import WHEELS, begin_marker, number, percentile, read_rows, replace_block, sig, write_csv, write_text  # noqa: E402

BEGIN = begin_marker("scripts/dynamic/detection.py")

# The promises (issue "dynamic plant", "Detection in a world that slips"), per 100 seeds.
DEAD_WITHIN_S = 0.3   # a free-rolling or locked wheel detected and isolated within this ...
DEAD_MIN = 95         # ... in at least this many of 100 seeds
WEAK_WHEEL = "rear_left"
ONSET_S = 20.0
WEAK_WHEEL_NUMBER = WHEELS.index(WEAK_WHEEL) + 1


def isolated(r):
    """The run's one event detected on its wheel, nothing missed, no alarm on another wheel."""
    return r["fdi_detections"] == "1" and r["fdi_missed"] == "0" and r["fdi_false_alarms"] == "0"


def delays_ms(rs):
    d = [1e3 * number(r["detection_delay_max_s"]) for r in rs if isolated(r)]
    if not d:
        return math.nan, math.nan, math.nan
    return percentile(d, 0.5), percentile(d, 0.95), max(d)


def fault_of(text):
    """wheel, type, health of a faults.0 grid value such as {wheel: rear_left, type: locked, onset: 20.0}."""
    f = dict(re.findall(r"(\w+): ([\w.]+)", text))
    return f["wheel"], f.get("type", "weak"), f.get("health", "")


def motor_limits(resolved_yaml):
    """tau_stall, omega_free, tau_max of the resolved scenario's plant.motor line."""
    with open(resolved_yaml, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"motor: \{stall_torque: ([\d.e+-]+), free_speed: ([\d.e+-]+), max_torque: ([\d.e+-]+)", text)
    return tuple(float(x) for x in m.groups())


def harmless_point(load_dir):
    """The lowest torque fraction with which the weak wheel still meets every torque the healthy run asked of it
    after the onset: max over t >= onset of |tau| / (the motor's limit at that speed)."""
    stall, free, tmax = motor_limits(os.path.join(load_dir, "scenario.resolved.yaml"))
    rows = read_rows(os.path.join(load_dir, "timeseries.csv"))
    tau_col = f"torque_{WEAK_WHEEL_NUMBER}_{WEAK_WHEEL}_Nm"
    w_col = f"wheel_speed_{WEAK_WHEEL_NUMBER}_{WEAK_WHEEL}_rad_s"
    worst = 0.0
    for r in rows:
        if number(r["t_s"]) < ONSET_S or r[tau_col] in ("", "nan"):
            continue
        tau, w = number(r[tau_col]), number(r[w_col])
        if math.isnan(tau):
            continue
        limit = min(tmax, stall * (1.0 - abs(w) / free))  # the torque-speed line in the direction of the motion
        worst = max(worst, abs(tau) / limit)
    return worst


def tables(runs_dir, out_dir):
    healthy = read_rows(os.path.join(runs_dir, "healthy", "runs.csv"))
    dead = read_rows(os.path.join(runs_dir, "dead", "runs.csv"))
    weak = read_rows(os.path.join(runs_dir, "weak", "runs.csv"))
    for name, rs in (("healthy", healthy), ("dead", dead), ("weak", weak)):
        assert all(r["status"] == "ok" for r in rs), f"{name}: a run failed"
        assert all(r["plant_unconverged_steps"] == "0" for r in rs), f"{name}: a plant step did not converge"

    det = [["fault", "wheel", "health", "mass_kg", "seeds", "onset_speed_min_rad_s", "isolated",
            f"within_{DEAD_WITHIN_S}s", "delay_p50_ms", "delay_p95_ms", "delay_max_ms", "false_alarm_runs",
            "rms_pos_p50_m"]]
    fa = [int(r["fdi_false_alarms"]) for r in healthy]
    det.append(["none", "", "1", "15", len(healthy), "", "", "", "", "", "", sum(1 for x in fa if x > 0),
                sig(percentile([number(r["rms_pos_m"]) for r in healthy], 0.5), 6)])
    order = [(w, t) for t in ("free_rolling", "locked") for w in WHEELS]
    for wheel, kind in order:
        rs = [r for r in dead if fault_of(r["faults.0"])[:2] == (wheel, kind)]
        within = sum(1 for r in rs if isolated(r) and number(r["detection_delay_max_s"]) <= DEAD_WITHIN_S + 1e-12)
        p50, p95, mx = delays_ms(rs)
        det.append([kind, wheel, "0", "15", len(rs), sig(min(number(r["onset_speed_min_rad_s"]) for r in rs), 3),
                    sum(1 for r in rs if isolated(r)), within, sig(p50), sig(p95), sig(mx),
                    sum(1 for r in rs if r["fdi_false_alarms"] != "0"),
                    sig(percentile([number(r["rms_pos_m"]) for r in rs], 0.5), 6)])
    write_csv(os.path.join(out_dir, "detection.csv"), det[1:], det[0])

    loads = sorted({r["plant"] for r in weak}, key=lambda p: float(re.search(r"mass: ([\d.]+)", p).group(1)))
    masses = [re.search(r"mass: ([\d.]+)", p).group(1) for p in loads]
    lam_star = {m: harmless_point(os.path.join(runs_dir, f"load_{m}")) for m in masses}
    wk = [["mass_kg", "health", "harmless_above", "seeds", "isolated", "delay_p50_ms", "delay_p95_ms", "delay_max_ms",
           "false_alarm_runs", "torque_limited_runs", "torque_limited_time_max_s", "rms_pos_p50_m"]]
    tl_col = f"torque_limited_time_{WEAK_WHEEL}_s"
    for p, m in zip(loads, masses):
        for h in ["1.0", "0.9", "0.7", "0.5", "0.3", "0.2", "0.15", "0.1", "0.07", "0.06"]:
            rs = [r for r in weak if r["plant"] == p and fault_of(r["faults.0"])[2] == h]
            if not rs:
                continue
            p50, p95, mx = delays_ms(rs)
            tl = [number(r[tl_col]) for r in rs]
            wk.append([f"{float(m):g}", h, sig(lam_star[m], 3), len(rs),
                       "" if h == "1.0" else sum(1 for r in rs if isolated(r)), sig(p50), sig(p95), sig(mx),
                       sum(1 for r in rs if r["fdi_false_alarms"] != "0"), sum(1 for t in tl if t > 0), sig(max(tl), 4),
                       sig(percentile([number(r["rms_pos_m"]) for r in rs], 0.5), 6)])
    write_csv(os.path.join(out_dir, "weak.csv"), wk[1:], wk[0])
    write_text(os.path.join(out_dir, "detection.md"), markdown(det, wk))


def markdown(det, wk):
    d = [dict(zip(det[0], r)) for r in det[1:]]
    w = [dict(zip(wk[0], r)) for r in wk[1:]]
    none = d[0]
    md = ["Generated by scripts/dynamic.sh from scenarios/sweeps/dynamic_fdi_{healthy,dead,weak}.yaml on "
          "`scenarios/dynamic/circle_estimated.yaml`: the Table 1 circle on the dynamic plant, wheels 2 % larger than "
          "the controller's model, 4096-tick encoders and motor currents (sigma 0.01 N m) read at 1 kHz, health "
          "estimated, column_removal; 100 seeds per row (results/dynamic/detection.csv, weak.csv).", "",
          f"False alarms in {none['seeds']} healthy 60-s runs: {none['false_alarm_runs']} runs with any.", "",
          f"A dead wheel at {ONSET_S:g} s (runs end 1.5 s later):", "",
          "| fault | wheel | speed at onset [rad/s] | isolated | within 0.3 s | delay p50 / p95 / max [ms] | RMS p50 [mm] |",
          "|---|---|---|---|---|---|---|"]
    for r in d[1:]:
        md.append(f"| {r['fault']} | {r['wheel']} | {r['onset_speed_min_rad_s']} | {r['isolated']}/{r['seeds']} | "
                  f"{r[f'within_{DEAD_WITHIN_S}s']}/{r['seeds']} | {r['delay_p50_ms']} / {r['delay_p95_ms']} / "
                  f"{r['delay_max_ms']} | {sig(1e3 * number(r['rms_pos_p50_m']), 3)} |")
    observed = {}
    for m in dict.fromkeys(r["mass_kg"] for r in w):
        ok = None
        for r in sorted((r for r in w if r["mass_kg"] == m), key=lambda r: -float(r["health"])):
            if int(r["torque_limited_runs"]) != 0:
                break
            ok = r["health"]
        observed[m] = ok
    md += ["", f"A weak motor ({WEAK_WHEEL}, torque x lambda from {ONSET_S:g} s, runs end 5 s later) under three loads. "
           "Harmless above (a bound): the lowest lambda with which that motor still meets every torque the healthy "
           "run asks of it after the onset, max |tau| / (the torque-speed limit at that speed); above it the wheel "
           "cannot reach its torque limit. Below it the other wheels take over part of the load, so the fault stays "
           "harmless further down: " + "; ".join(f"{m} kg: no run at the torque limit down to lambda = {observed[m]}"
                                                for m in observed) + ".", "",
           "| mass [kg] | lambda | harmless above | isolated | delay p50 / p95 / max [ms] | false-alarm runs | τ-limited runs | τ-limited max [s] | RMS p50 [mm] |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in w:
        iso = "–" if r["health"] == "1.0" else f"{r['isolated']}/{r['seeds']}"
        dl = "–" if r["health"] == "1.0" or not r["delay_p50_ms"] else \
            f"{r['delay_p50_ms']} / {r['delay_p95_ms']} / {r['delay_max_ms']}"
        md.append(f"| {r['mass_kg']} | {r['health']} | {r['harmless_above']} | {iso} | {dl} | {r['false_alarm_runs']} | "
                  f"{r['torque_limited_runs']}/{r['seeds']} | {r['torque_limited_time_max_s']} | "
                  f"{sig(1e3 * number(r['rms_pos_p50_m']), 3)} |")
    return "\n".join(md) + "\n"


def check(out_dir, seeds=100):
    fails = []
    scale = seeds / 100
    for r in read_rows(os.path.join(out_dir, "detection.csv")):
        tag = f"{r['fault']} {r['wheel']}".strip()
        if r["fault"] == "none":
            if r["false_alarm_runs"] != "0":
                fails.append(f"healthy: false alarms in {r['false_alarm_runs']}/{r['seeds']} runs")
            continue
        if int(r[f"within_{DEAD_WITHIN_S}s"]) < math.ceil(DEAD_MIN * scale):
            fails.append(f"{tag}: detected and isolated within {DEAD_WITHIN_S} s in {r[f'within_{DEAD_WITHIN_S}s']}/{r['seeds']}")
    for r in read_rows(os.path.join(out_dir, "weak.csv")):
        tag = f"weak {r['mass_kg']} kg lambda {r['health']}"
        if r["false_alarm_runs"] != "0":
            fails.append(f"{tag}: false alarms in {r['false_alarm_runs']}/{r['seeds']} runs")
        # The harmless point is what it claims: above it the weak wheel never reaches its torque limit.
        if float(r["health"]) > float(r["harmless_above"]) and r["torque_limited_runs"] != "0":
            fails.append(f"{tag}: above the harmless point {r['harmless_above']} but torque-limited in "
                         f"{r['torque_limited_runs']}/{r['seeds']} runs")
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        sys.exit(1)
    print(f"dynamic detection: every promised number holds ({seeds} seeds)")


def readme(out_dir):
    with open(os.path.join(out_dir, "detection.md"), encoding="utf-8") as f:
        block = f.read()
    replace_block(os.path.join(ROOT, "docs", "fdi.md"), block, BEGIN)


if __name__ == "__main__":
    a = sys.argv[1:]
    if len(a) == 3 and a[0] == "tables":
        tables(a[1], a[2])
    elif len(a) in (2, 3) and a[0] == "check":
        check(a[1], int(a[2]) if len(a) == 3 else 100)
    elif len(a) == 2 and a[0] == "readme":
        readme(a[1])
    else:
        sys.exit(__doc__)
