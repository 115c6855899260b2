#!/usr/bin/env python3
"""An independent implementation of the dynamic plant (docs/dynamics.md), written from the equations and not from
src/core/dynamics.cpp, against which ftcsim's plant is checked on five manoeuvres.

For each manoeuvre ftcsim runs the closed loop and writes its time series; this script takes the wheel commands
ftcsim's allocator issued (qdot, held over each control step) and integrates the same plant from the same start
in open loop with scipy's stiff LSODA solver (or Radau with --radau) at rtol 1e-10, atol 1e-12 between motor
samples, with the same sampled PI loops (conditional integration) and the torque-speed clip evaluated
continuously. The pose of both is compared at every sample: max_k (|p_ftcsim - p_ref| + r_c |psi_ftcsim -
psi_ref|) over the distance travelled by the body and r_c times the angle turned, r_c the half diagonal, must
stay below 1e-3 (the issue's bound). ftcsim's plant is first order in its step h: on the circle it runs again
with plant.substeps 8 (h = T / 8), and the difference must shrink at least 4 x.

  dynamic_reference.py FTCSIM_BINARY [--radau]     exit 0 when every manoeuvre agrees; prints the figures

Needs numpy and scipy (Debian python3-numpy, python3-scipy).
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.integrate import solve_ivp

G = 9.80665  # [m/s^2]
TOLERANCE = 1e-3  # of the path length

# The plant of every manoeuvre: ftcsim's documented defaults (docs/dynamics.md, "Defaults"), written out here
# and in the scenario, so that neither side relies on the other's defaults.
P = dict(a=0.05, L=0.30, d=0.20, gamma_deg=[-45.0, 45.0, -45.0, 45.0], m=15.0, Iz=0.65, Jw=1e-3, bw=2e-3, mu=0.7,
         vs=0.01, crr=0.03, tau_stall=2.38, w_free=32.7, tau_max=2.38, kp=0.5, ki=10.0, T=1e-3)
WHEELS = ["front_left", "rear_left", "rear_right", "front_right"]
# Contact points (x_i, y_i): front_left (+L, +d), rear_left (-L, +d), rear_right (-L, -d), front_right (+L, -d).
SIGNS = [(1, 1), (-1, 1), (-1, -1), (1, -1)]

MANOEUVRES = {
    "straight": dict(trajectory="{type: line, velocity: [0.3, 0.0]}", duration=3.0),
    "sideways": dict(trajectory="{type: line, velocity: [0.0, 0.3]}", duration=3.0),
    # In place at 1 rad/s: heading tangent to a 1 cm circle run at 1 cm/s.
    "spin": dict(trajectory="{type: circle, radius: 0.01, speed: 0.01, heading: tangent}", duration=3.0),
    "circle": dict(trajectory="{type: circle, radius: 1.0, speed: 0.3, center: [-1.0, 0.0]}", duration=6.0),
    "circle, rear_left locked at 3 s": dict(trajectory="{type: circle, radius: 1.0, speed: 0.3, center: [-1.0, 0.0]}",
                                            duration=6.0, fault="{wheel: rear_left, type: locked, onset: 3.0}",
                                            locked=1, onset=3.0),
    "circle, front_right free-rolling at 3 s": dict(
        trajectory="{type: circle, radius: 1.0, speed: 0.3, center: [-1.0, 0.0]}", duration=6.0,
        fault="{wheel: front_right, type: free_rolling, onset: 3.0}", free=3, onset=3.0),
}


def scenario_yaml(man, substeps):
    fault = f"faults:\n  - {man['fault']}\n" if "fault" in man else ""
    initial = f"initial_pose: {man['initial']}\n" if "initial" in man else ""
    return (f"name: reference\n"
            f"robot: {{wheel_radius: {P['a']}, half_length: {P['L']}, half_width: {P['d']}, "
            f"roller_angles_deg: [{', '.join(str(g) for g in P['gamma_deg'])}]}}\n"
            f"plant:\n  type: dynamic\n  mass: {P['m']}\n  yaw_inertia: {P['Iz']}\n  wheel_inertia: {P['Jw']}\n"
            f"  wheel_damping: {P['bw']}\n  friction: {P['mu']}\n  slip_velocity: {P['vs']}\n"
            f"  rolling_resistance: {P['crr']}\n  substeps: {substeps}\n"
            f"  motor: {{stall_torque: {P['tau_stall']}, free_speed: {P['w_free']}, max_torque: {P['tau_max']}, "
            f"kp: {P['kp']}, ki: {P['ki']}, period: {P['T']}}}\n"
            f"{fault}"
            f"controller: {{allocation: pinv, gain: 2.0}}\n"
            f"trajectory: {man['trajectory']}\n{initial}"
            f"simulation: {{dt: {P['T']}, duration: {man['duration']}}}\n")


def run_ftcsim(binary, man, work, substeps=1):
    path = os.path.join(work, f"s{substeps}.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(scenario_yaml(man, substeps))
    out = os.path.join(work, f"out{substeps}")
    subprocess.run([binary, "run", path, "--out", out, "--timeseries", "-q"], check=True)
    with open(os.path.join(out, "timeseries.csv"), newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t_s"]) for r in rows])
    pose = np.array([[float(r["x_m"]), float(r["y_m"]), float(r["psi_rad"])] for r in rows])
    qdot = np.array([[float(r[f"qdot_{i + 1}_{w}_rad_s"]) for i, w in enumerate(WHEELS)] for r in rows])
    return t, pose, qdot


class Plant:
    def __init__(self):
        self.x = np.array([sx * P["L"] for sx, _ in SIGNS])
        self.y = np.array([sy * P["d"] for _, sy in SIGNS])
        s = np.tan(np.radians(P["gamma_deg"]))
        self.c = 1.0 / np.sqrt(1.0 + s * s)  # cos(gamma)
        self.n = np.stack([self.c, s * self.c], axis=1)  # across the roller
        self.e = np.stack([-s * self.c, self.c], axis=1)  # along the roller axis
        self.N = np.full(4, P["m"] * G / 4.0)

    def clip(self, request, omega):
        line = P["tau_stall"] * (1.0 - omega * np.sign(request) / P["w_free"])
        lim = np.maximum(0.0, np.minimum(P["tau_max"], line))
        return np.clip(request, -lim, lim)

    def rhs(self, _t, z, request, gain, locked):
        px, py, psi, u, v, r = z[:6]
        omega = z[6:].copy()
        if locked is not None:
            omega[locked] = 0.0
        vcx = u - r * self.y
        vcy = v + r * self.x
        sigma = self.n[:, 0] * vcx + self.n[:, 1] * vcy - P["a"] * self.c * omega
        rho = self.e[:, 0] * vcx + self.e[:, 1] * vcy
        sat = lambda q: q / np.sqrt(1.0 + q * q)  # noqa: E731
        f = -P["mu"] * self.N * sat(sigma / P["vs"])
        g = -P["crr"] * self.N * sat(rho / P["vs"])
        Fx = f * self.n[:, 0] + g * self.e[:, 0]
        Fy = f * self.n[:, 1] + g * self.e[:, 1]
        tau = gain * self.clip(request, omega)
        du = (Fx.sum()) / P["m"] + r * v
        dv = (Fy.sum()) / P["m"] - r * u
        dr = (self.x * Fy - self.y * Fx).sum() / P["Iz"]
        domega = (tau - P["a"] * self.c * f - P["bw"] * omega) / P["Jw"]
        if locked is not None:
            domega[locked] = 0.0
        return np.concatenate([[math.cos(psi) * u - math.sin(psi) * v, math.sin(psi) * u + math.cos(psi) * v, r,
                                du, dv, dr], domega])


def reference(man, t, pose0, qdot, method):
    plant = Plant()
    z = np.concatenate([pose0, np.zeros(3), np.zeros(4)])
    integral = np.zeros(4)
    out = [z[:3].copy()]
    onset = man.get("onset", math.inf)
    for k in range(len(t) - 1):
        faulty = t[k] >= onset - 1e-9
        locked = man["locked"] if faulty and "locked" in man else None
        gain = np.ones(4)
        if faulty and "free" in man:
            gain[man["free"]] = 0.0
        if locked is not None:
            z[6 + locked] = 0.0
        # The PI sample: the request held over the period; conditional integration.
        omega = z[6:]
        err = qdot[k] - omega
        request = P["kp"] * err + P["ki"] * integral
        clipped = plant.clip(request, omega) != request
        integral = integral + np.where(~clipped | (err * request < 0.0), err * P["T"], 0.0)
        sol = solve_ivp(plant.rhs, (t[k], t[k + 1]), z, method=method, rtol=1e-10, atol=1e-12,
                        args=(request, gain, locked))
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed at t = {t[k]}: {sol.message}")
        z = sol.y[:, -1]
        out.append(z[:3].copy())
    return np.array(out)


def difference(pose, ref, k0=0):
    """(max difference [m], path length [m]) from sample k0 on, headings weighted by the half diagonal; from k0 > 0
    the difference is the growth since k0 (|d(k) - d(k0)| of the difference vectors)."""
    r_c = math.hypot(P["L"], P["d"])
    dv = (pose - ref)[k0:]
    dv = dv - dv[0] if k0 > 0 else dv
    dp = np.hypot(dv[:, 0], dv[:, 1]) + r_c * np.abs(dv[:, 2])
    steps = np.diff(ref[k0:], axis=0)
    return dp.max(), np.hypot(steps[:, 0], steps[:, 1]).sum() + r_c * np.abs(steps[:, 2]).sum()


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    binary = os.path.abspath(sys.argv[1])
    method = "Radau" if "--radau" in sys.argv[2:] else "LSODA"
    failed = []
    with tempfile.TemporaryDirectory() as work:
        for name, man in MANOEUVRES.items():
            t, pose, qdot = run_ftcsim(binary, man, work)
            ref = reference(man, t, pose[0], qdot, method)
            dmax, length = difference(pose, ref)
            ok = length > 0.1 and dmax / length < TOLERANCE
            print(f"{name:40s} path {length:.4f} m, max difference {dmax:.3e} m = {dmax / length:.2e} of the path "
                  f"({'ok' if ok else 'FAIL'}: < {TOLERANCE:g})")
            if not ok:
                failed.append(name)
            if "onset" in man:  # what the fault adds: the growth of the difference from the onset on
                k0 = int(np.searchsorted(t, man["onset"] - 1e-9))
                g, glen = difference(pose, ref, k0)
                ok = g / glen < TOLERANCE
                print(f"{'  from the onset on':40s} path {glen:.4f} m, growth {g:.3e} m = {g / glen:.2e} of the path "
                      f"({'ok' if ok else 'FAIL'}: < {TOLERANCE:g})")
                if not ok:
                    failed.append(name + ", from the onset on")
            if name == "circle":  # first order: a plant step 8 x shorter, the difference at least 4 x smaller
                t8, pose8, qdot8 = run_ftcsim(binary, man, work, substeps=8)
                d8, _ = difference(pose8, reference(man, t8, pose8[0], qdot8, method))
                ok = d8 < dmax / 4
                print(f"{'circle, plant.substeps 8':40s} max difference {d8:.3e} m, {dmax / d8:.1f} x smaller "
                      f"({'ok' if ok else 'FAIL'}: > 4 x)")
                if not ok:
                    failed.append("circle, plant.substeps 8")
    if failed:
        sys.exit(f"error: the dynamic plant disagrees with the reference on: {', '.join(failed)}")


if __name__ == "__main__":
    main()
