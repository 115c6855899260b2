"""A custom fault detector in Python, plugged into ftcsim's loop as the estimator stage: a windowed
least-squares estimate of each wheel's health from the encoders,
    lambda_w = sum(m_w omega_meas_w) / sum(m_w^2)   over windows of W samples,
that declares a fault after K windows in a row below 1 - DROP, against the built-in CUSUM and RLS detector
(docs/fdi.md) on the same scenario and seed.
Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/custom_detector.py [--quick]"""
import sys

import numpy as np

import ftcsim

W = 100          # window [samples]: 0.1 s at dt = 1 ms
K = 3            # windows in a row below 1 - DROP before an alarm
DROP = 0.3       # a health below 0.7 is a fault [-]
DEAD = 0.15      # an estimate below this: the wheel is dead, Hhat = 0 [-]
MIN_EXCITATION = 1.0  # sum of m^2 over a window below this [rad^2/s^2]: the wheel hardly turned, no estimate


class RatioDetector:
    def __init__(self):
        self.smy, self.smm = np.zeros(4), np.zeros(4)
        self.n, self.low = 0, np.zeros(4, dtype=int)
        self.Hhat = np.ones(4)

    def __call__(self, inp):
        self.smy += inp.m * inp.omega_meas
        self.smm += inp.m * inp.m
        self.n += 1
        if self.n == W:
            ok = self.smm > MIN_EXCITATION
            lam = np.divide(self.smy, self.smm, out=np.ones(4), where=ok)
            self.low = np.where(ok & (lam < 1 - DROP), self.low + 1, np.where(ok, 0, self.low))
            for w in np.flatnonzero((self.low >= K) & (self.Hhat == 1)):
                self.Hhat[w] = 0.0 if lam[w] < DEAD else float(np.clip(lam[w], 0, 1))
            self.smy[:], self.smm[:], self.n = 0, 0, 0
        return self.Hhat


scenario = ftcsim.load("scenarios/examples/circle_one_fault_estimated.yaml",  # front-left dead at 20 s, noisy encoders
                       set={"simulation.duration": 30 if "--quick" in sys.argv else 65})
for name, r in [("CUSUM + RLS (built-in)", ftcsim.run(scenario)),
                ("windowed ratio (Python)", ftcsim.run(scenario, estimator=RatioDetector()))]:
    h = r.summary["health_stage"]
    delays = [e["delay_s"] for e in h["events"] if e["detected"]]
    delay = f"{delays[0]:.3f} s" if delays else "not detected"
    print(f"{name:26s} detection delay {delay}, false alarms {h['false_alarms']['count']}, "
          f"rms pose {r.metrics['rms']['pose']:.5f} m")
