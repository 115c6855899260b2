#!/usr/bin/env python3
"""Active fault tolerance: detection, estimation and Monte Carlo tables (docs/fdi.md). Standard library only.

  report.py tables RUNS_DIR OUT_DIR   detection.csv, healthy.csv, monte_carlo.csv and summary.md from
                                      RUNS_DIR/{detection,healthy,monte_carlo} (the shipped fdi_* sweeps)
  report.py check OUT_DIR [SEEDS]     fail unless the numbers docs/fdi.md promises hold (scaled to SEEDS seeds)
  report.py readme OUT_DIR            refresh the generated blocks of README.md and docs/fdi.md
"""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts", "common"))
from ftcsim_out import WHEELS, begin_marker, number, percentile, read_rows, replace_block, sig, write_csv  # noqa: E402

BEGIN = begin_marker("scripts/fdi/report.py")

# The promises of docs/fdi.md (issue "active fault tolerance"), per 100 seeds.
DETECT_FAST_S = 0.1         # detected and isolated within this ...
DETECT_FAST_MIN = 95        # ... in at least this many of 100 seeds
DETECT_SLOW_S = 0.3         # and within this in all of them
MIN_ONSET_SPEED_RAD_S = 1.0  # the promise holds for a wheel turning at least this fast at the onset
ESTIMATE_TOL = 0.02         # |lambda_hat - lambda| 1 s after the onset ...
ESTIMATE_MIN = 95           # ... in at least this many of 100 seeds
RMS_RATIO_MAX = 1.5         # median RMS with estimated health <= this x median with true health


def detection_rows(runs_dir):
    out = []
    runs = read_rows(os.path.join(runs_dir, "detection", "runs.csv"))
    for wheel in WHEELS:
        for health in ["0", "0.3", "0.7"]:
            rs = [r for r in runs if r["failed_wheel_names"] == wheel and r["health"] == health]
            assert all(r["status"] == "ok" for r in rs), f"detection {wheel} {health}: a run failed"
            delays = [number(r["detection_delay_max_s"]) for r in rs]
            right = [r for r in rs if r["fdi_detections"] == "1" and r["fdi_missed"] == "0" and r["fdi_false_alarms"] == "0"]
            fast = sum(1 for r in right if number(r["detection_delay_max_s"]) <= DETECT_FAST_S + 1e-12)
            slow = sum(1 for r in right if number(r["detection_delay_max_s"]) <= DETECT_SLOW_S + 1e-12)
            errs = [number(r["estimate_error_1s_max"]) for r in rs]
            good = sum(1 for e in errs if e <= ESTIMATE_TOL)
            ok_delays = [d for d in delays if not math.isnan(d)]
            out.append({
                "wheel": wheel, "health": health, "seeds": len(rs),
                "onset_speed_rad_s": min(number(r["onset_speed_min_rad_s"]) for r in rs),
                "isolated": len(right), "within_0.1s": fast, "within_0.3s": slow,
                "delay_p50_s": percentile(ok_delays, 0.5) if ok_delays else math.nan,
                "delay_p95_s": percentile(ok_delays, 0.95) if ok_delays else math.nan,
                "delay_max_s": max(ok_delays) if ok_delays else math.nan,
                "estimate_within_0.02": good,
                "estimate_error_p95": percentile(errs, 0.95), "estimate_error_max": max(errs),
            })
    return out


def healthy_rows(runs_dir):
    runs = read_rows(os.path.join(runs_dir, "healthy", "runs.csv"))
    assert all(r["status"] == "ok" for r in runs), "healthy: a run failed"
    fa = [int(r["fdi_false_alarms"]) for r in runs]
    return [{"seeds": len(runs), "duration_s": 60, "runs_with_false_alarms": sum(1 for x in fa if x > 0),
             "false_alarms": sum(fa)}]


def monte_carlo_rows(runs_dir):
    groups = read_rows(os.path.join(runs_dir, "monte_carlo", "groups.csv"))
    out = []
    for g in groups:
        out.append({
            "wheel": g["failed_wheel_names"], "health_mode": g["controller.health"], "seeds": int(g["runs"]),
            "ok": int(g["ok"]),
            "rms_pos_m_mean": number(g["rms_pos_m_mean"]), "rms_pos_m_sd": number(g["rms_pos_m_sd"]),
            "rms_pos_m_p5": number(g["rms_pos_m_p5"]), "rms_pos_m_p50": number(g["rms_pos_m_p50"]),
            "rms_pos_m_p95": number(g["rms_pos_m_p95"]),
            "detection_delay_p50_s": number(g["detection_delay_max_s_p50"]),
            "detection_delay_p95_s": number(g["detection_delay_max_s_p95"]),
            "detection_delay_max_s": number(g["detection_delay_max_s_max"]),
            "false_alarm_rate": number(g["false_alarm_rate"]),
        })
    return out


def write_dicts(path, rows):
    """The rows (dicts of one shape) as CSV, floats to 6 significant digits."""
    write_csv(path, [[sig(v, 6) if isinstance(v, float) else v for v in r.values()] for r in rows], header=list(rows[0]))


def tables(runs_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    det, hea, mc = detection_rows(runs_dir), healthy_rows(runs_dir), monte_carlo_rows(runs_dir)
    write_dicts(os.path.join(out_dir, "detection.csv"), det)
    write_dicts(os.path.join(out_dir, "healthy.csv"), hea)
    write_dicts(os.path.join(out_dir, "monte_carlo.csv"), mc)
    n = det[0]["seeds"]
    # The encoders and the detector's window as the runs had them (the first case's summary).
    with open(os.path.join(runs_dir, "detection", "runs.jsonl"), encoding="utf-8") as f:
        hs = json.loads(f.readline())["health_stage"]
    sen = hs["sensors"]
    ticks = sen["encoder_ticks_per_revolution"]
    enc = (f"encoders of {ticks} counts per revolution (one speed reading sigma {sig(sen['encoder_sigma_rad_s'], 3)} rad/s) "
           f"plus noise sigma_enc = {sig(sen['encoder_noise_rad_s'], 3)} rad/s" if ticks else
           f"ideal encoders with noise sigma_enc = {sig(sen['encoder_noise_rad_s'], 3)} rad/s")
    md = []
    md.append(f"Circle of `scenarios/examples/circle_one_fault_estimated.yaml` (0.2 m/s, Kp = 2 1/s, dt = 1 ms), "
              f"{enc}, the speed residual over windows of {sig(1e3 * hs['fdi_window_s'], 3)} ms (sigma "
              f"{sig(hs['fdi_residual_sigma_rad_s'], 3)} rad/s), {n} seeds per row; regenerated by "
              "`scripts/fdi.sh` (numbers checked there).\n")
    md.append("Detection of a step fault at 20 s, health estimated (`scenarios/sweeps/fdi_detection.yaml`):\n")
    md.append("| wheel | health | \\|m\\| at onset [rad/s] | isolated | within 0.1 s | within 0.3 s | delay p50 / p95 / max [ms] | \\|lambda_hat - lambda\\| <= 0.02 at 1 s | error p95 / max |")
    md.append("|---|---|---|---|---|---|---|---|---|")
    for r in det:
        md.append(f"| {r['wheel']} | {r['health']} | {r['onset_speed_rad_s']:.2f} | {r['isolated']}/{n} | {r['within_0.1s']}/{n} | "
                  f"{r['within_0.3s']}/{n} | {1e3 * r['delay_p50_s']:.0f} / {1e3 * r['delay_p95_s']:.0f} / {1e3 * r['delay_max_s']:.0f} | "
                  f"{r['estimate_within_0.02']}/{n} | {sig(r['estimate_error_p95'], 2)} / {sig(r['estimate_error_max'], 2)} |")
    h = hea[0]
    md.append(f"\nFalse alarms in {h['seeds']} healthy 60-s runs (`fdi_healthy.yaml`): {h['false_alarms']} "
              f"({h['runs_with_false_alarms']} runs with any).\n")
    md.append("RMS position error over the 65-s run, complete fault at an onset each seed draws from 15..45 s, by the "
              "health the controller knows (`fdi_monte_carlo.yaml`, groups.csv):\n")
    md.append("| wheel | health | RMS p5 [mm] | RMS p50 [mm] | RMS p95 [mm] | p50 / true | detection delay p50 / p95 / max [ms] |")
    md.append("|---|---|---|---|---|---|---|")
    true_p50 = {r["wheel"]: r["rms_pos_m_p50"] for r in mc if r["health_mode"] == "true"}
    for r in mc:
        d = "" if math.isnan(r["detection_delay_p50_s"]) else (
            f"{1e3 * r['detection_delay_p50_s']:.0f} / {1e3 * r['detection_delay_p95_s']:.0f} / {1e3 * r['detection_delay_max_s']:.0f}")
        md.append(f"| {r['wheel']} | {r['health_mode']} | {1e3 * r['rms_pos_m_p5']:.4f} | {1e3 * r['rms_pos_m_p50']:.4f} | "
                  f"{1e3 * r['rms_pos_m_p95']:.4f} | {r['rms_pos_m_p50'] / true_p50[r['wheel']]:.4f} | {d} |")
    with open(os.path.join(out_dir, "summary.md") + ".tmp", "w") as f:
        f.write("\n".join(md) + "\n")
    os.replace(os.path.join(out_dir, "summary.md") + ".tmp", os.path.join(out_dir, "summary.md"))


def check(out_dir, seeds=100):
    scale = seeds / 100.0
    fails = []
    for r in read_rows(os.path.join(out_dir, "detection.csv")):
        tag = f"{r['wheel']} health {r['health']}"
        if number(r["onset_speed_rad_s"]) < MIN_ONSET_SPEED_RAD_S:
            fails.append(f"{tag}: the wheel turns at {r['onset_speed_rad_s']} rad/s at the onset (< {MIN_ONSET_SPEED_RAD_S})")
        if int(r["within_0.1s"]) < math.ceil(DETECT_FAST_MIN * scale):
            fails.append(f"{tag}: detected and isolated within {DETECT_FAST_S} s in {r['within_0.1s']}/{r['seeds']}")
        if int(r["within_0.3s"]) < int(r["seeds"]):
            fails.append(f"{tag}: detected and isolated within {DETECT_SLOW_S} s in {r['within_0.3s']}/{r['seeds']}")
        if int(r["estimate_within_0.02"]) < math.ceil(ESTIMATE_MIN * scale):
            fails.append(f"{tag}: |lambda_hat - lambda| <= {ESTIMATE_TOL} at 1 s in {r['estimate_within_0.02']}/{r['seeds']}")
    for r in read_rows(os.path.join(out_dir, "healthy.csv")):
        if int(r["false_alarms"]) != 0:
            fails.append(f"healthy runs: {r['false_alarms']} false alarm(s)")
    mc = read_rows(os.path.join(out_dir, "monte_carlo.csv"))
    true_p50 = {r["wheel"]: number(r["rms_pos_m_p50"]) for r in mc if r["health_mode"] == "true"}
    for r in mc:
        if int(r["ok"]) != int(r["seeds"]):
            fails.append(f"monte carlo {r['wheel']} {r['health_mode']}: {r['ok']}/{r['seeds']} runs ok")
        if r["health_mode"] == "estimated" and number(r["rms_pos_m_p50"]) > RMS_RATIO_MAX * true_p50[r["wheel"]]:
            fails.append(f"monte carlo {r['wheel']}: median RMS estimated {r['rms_pos_m_p50']} > {RMS_RATIO_MAX} x true")
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        sys.exit(1)
    print(f"fdi: every promised number holds ({seeds} seeds)")


def readme(out_dir):
    with open(os.path.join(out_dir, "summary.md")) as f:
        block = f.read()
    replace_block(os.path.join(ROOT, "README.md"), block, BEGIN)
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
