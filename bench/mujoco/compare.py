#!/usr/bin/env python3
"""ftcsim's dynamic plant against a roller-level MuJoCo model of the same base (docs/dynamics.md, "Against
MuJoCo"). Writes the MJCF (a chassis on a free joint; four wheels on hinges, each with N passive rollers on
hinges, capsules at 45 degrees that touch a plane with Coulomb friction mu), runs the manoeuvres of
tests/reference/dynamic_reference.py through ftcsim, drives the MuJoCo model with ftcsim's wheel commands through
the same PI loops (bench/mujoco/mecanum_drive.cpp) in open loop, and compares the poses.

  compare.py FTCSIM DRIVER OUT_DIR      writes OUT_DIR/mujoco.csv and OUT_DIR/mujoco.md
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "reference"))
import dynamic_reference as ref  # noqa: E402  the manoeuvres and the plant's numbers

P = ref.P
N_ROLLERS = 10
R_ROLLER = 0.012  # [m]
HALF_LENGTH = 0.02  # [m], of each roller's capsule axis
M_ROLLER = 0.01  # [kg]
M_WHEEL = 0.4  # [kg], the hub
TIMESTEP = 1e-4  # [s]


def mjcf(x0, y0, psi0):
    a, L, d = P["a"], P["L"], P["d"]
    r_c = a - R_ROLLER
    m_assembly = M_WHEEL + N_ROLLERS * M_ROLLER
    # The hub's spin inertia makes the wheel's J_w with its rollers; the chassis's mass and yaw inertia make
    # ftcsim's m and I_z with the four wheel assemblies at (+-L, +-d).
    jw_hub = P["Jw"] - N_ROLLERS * M_ROLLER * r_c ** 2
    m_chassis = P["m"] - 4 * m_assembly
    iz_chassis = P["Iz"] - 4 * m_assembly * (L * L + d * d) - 4 * 5e-4
    n_normal = P["m"] * ref.G / 4
    roll_friction = P["crr"] * n_normal * R_ROLLER  # [N m]: c_rr N as a torque on the loaded roller
    out = [f'<mujoco model="mecanum">',
           f'  <option timestep="{TIMESTEP}" integrator="Euler" cone="elliptic" gravity="0 0 {-ref.G}"/>',
           '  <worldbody>',
           f'    <geom name="floor" type="plane" size="100 100 0.1" contype="0" conaffinity="1" condim="3" '
           f'friction="{P["mu"]} 0 0"/>',
           f'    <body name="chassis" pos="{x0} {y0} {a}" euler="0 0 {psi0}">',
           '      <freejoint/>',
           f'      <inertial pos="0 0 0" mass="{m_chassis}" diaginertia="{iz_chassis / 2} {iz_chassis / 2} {iz_chassis}"/>']
    for w, (sx, sy) in enumerate(ref.SIGNS):
        name = ref.WHEELS[w]
        s = math.tan(math.radians(P["gamma_deg"][w]))
        c = 1 / math.sqrt(1 + s * s)
        out += [f'      <body name="wheel_{name}" pos="{sx * L} {sy * d} 0">',
                f'        <joint name="wheel_{name}" type="hinge" axis="0 1 0" damping="{P["bw"]}"/>',
                f'        <inertial pos="0 0 0" mass="{M_WHEEL}" diaginertia="5e-4 {jw_hub} 5e-4"/>']
        for k in range(N_ROLLERS):
            phi = 2 * math.pi * k / N_ROLLERS
            p = (r_c * math.cos(phi), 0.0, r_c * math.sin(phi))
            t = (-math.sin(phi), 0.0, math.cos(phi))  # the rim's tangent; x at the bottom
            # The roller's axle lies along n_i = (cos gamma, sin gamma) where it touches the floor: the only
            # direction its contact resists; it rolls freely along e_i.
            ax = (c * t[0], s * c, c * t[2])
            fa = " ".join(f"{h * HALF_LENGTH * v:.9g}" for h in (-1, 1) for v in ax)
            out += [f'        <body name="roller_{name}_{k}" pos="{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}">',
                    f'          <joint type="hinge" axis="{ax[0]:.9g} {ax[1]:.9g} {ax[2]:.9g}" frictionloss="{roll_friction:.9g}"/>',
                    f'          <geom type="capsule" fromto="{fa}" size="{R_ROLLER}" mass="{M_ROLLER}" contype="1" '
                    f'conaffinity="0" condim="3" friction="{P["mu"]} 0 0"/>',
                    '        </body>']
        out.append('      </body>')
    out += ['    </body>', '  </worldbody>', '  <actuator>']
    out += [f'    <motor name="motor_{n}" joint="wheel_{n}" gear="1"/>' for n in ref.WHEELS]
    out += ['  </actuator>', '</mujoco>', '']
    return "\n".join(out)


def read_pose(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return np.array([[float(r["x_m"]), float(r["y_m"]), float(r["psi_rad"])] for r in rows])


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    ftcsim, driver, out_dir = (os.path.abspath(a) for a in sys.argv[1:])
    r_c = math.hypot(P["L"], P["d"])
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name, man in ref.MANOEUVRES.items():
            t, pose, qdot = ref.run_ftcsim(ftcsim, man, work)
            ts = os.path.join(work, "out1", "timeseries.csv")
            model = os.path.join(work, "m.xml")
            with open(model, "w") as f:
                f.write(mjcf(pose[0, 0], pose[0, 1], pose[0, 2]))
            fault, wheel = ("locked", man["locked"]) if "locked" in man else (
                ("free_rolling", man["free"]) if "free" in man else ("none", 0))
            mj_out = os.path.join(work, "mj.csv")
            # In the temporary directory: MuJoCo writes MUJOCO_LOG.TXT into the working directory on a warning.
            subprocess.run([driver, model, ts, mj_out, fault, str(wheel), str(man.get("onset", 1e9))], check=True,
                           cwd=work)
            mj = read_pose(mj_out)
            rel = pose - pose[0]
            dv = rel - mj
            dp = np.hypot(dv[:, 0], dv[:, 1]) + r_c * np.abs(dv[:, 2])
            steps = np.diff(rel, axis=0)
            length = np.hypot(steps[:, 0], steps[:, 1]).sum() + r_c * np.abs(steps[:, 2]).sum()
            rows.append([name, f"{length:.4f}", f"{dp.max():.4g}", f"{dp.max() / length:.3g}",
                         f"{math.hypot(dv[-1, 0], dv[-1, 1]):.4g}", f"{dv[-1, 2]:.4g}"])
            print(f"{name:40s} path {length:.3f} m: max difference {dp.max():.4f} m = {dp.max() / length:.3g} of the path; "
                  f"final position {math.hypot(dv[-1, 0], dv[-1, 1]):.4f} m, heading {dv[-1, 2]:.4f} rad")
    os.makedirs(out_dir, exist_ok=True)
    header = ["manoeuvre", "path_m", "max_difference_m", "of_path", "final_position_difference_m", "final_heading_difference_rad"]
    tmp = os.path.join(out_dir, ".mujoco.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)
    os.replace(tmp, os.path.join(out_dir, "mujoco.csv"))
    md = ["Generated by scripts/mujoco-compare.sh: ftcsim's dynamic plant against a roller-level MuJoCo model "
          f"({N_ROLLERS} passive rollers per wheel, capsules of radius {R_ROLLER} m, MuJoCo's soft contacts, "
          f"timestep {TIMESTEP} s), both driven by ftcsim's wheel commands through the same 1 kHz PI loops, MuJoCo "
          "in open loop. Differences: max over the run of |Δp| + r_c |Δψ| (r_c the half diagonal), and at the end.", "",
          "| manoeuvre | path [m] | max difference [m] | of the path | final Δ position [m] | final Δ heading [rad] |",
          "|---|---|---|---|---|---|"]
    md += ["| " + " | ".join(r) + " |" for r in rows]
    tmp = os.path.join(out_dir, ".mujoco.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(md) + "\n")
    os.replace(tmp, os.path.join(out_dir, "mujoco.md"))
    print(f"wrote {out_dir}/mujoco.csv and mujoco.md")


if __name__ == "__main__":
    main()
