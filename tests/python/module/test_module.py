"""The Python module against the CLI: the same messages for bad input, the same summary.json and time series for
every shipped example. Run by ctest with FTCSIM_BIN (the CLI) and PYTHONPATH (build/python) set."""
import csv
import glob
import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

import ftcsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BIN = os.environ["FTCSIM_BIN"]
BAD = sorted(glob.glob(os.path.join(ROOT, "tests", "data", "bad", "*.yaml")))
EXAMPLES = sorted(glob.glob(os.path.join(ROOT, "scenarios", "examples", "*.yaml")))
GOOD = os.path.join(ROOT, "tests", "data", "good", "unicode_name.yaml")
CIRCLE = os.path.join(ROOT, "scenarios", "examples", "circle_one_fault_weighted.yaml")


def cli(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True)


def cli_error(*args):
    r = cli(*args)
    assert r.returncode == 2 and r.stderr.startswith("error: ") and r.stderr.count("\n") == 1, r.stderr
    return r.stderr[len("error: "):-1]


def cli_summary(tmp_path, path, *args):
    out = tmp_path / "out"
    r = cli("run", path, "-q", "--out", str(out), *args)
    assert r.returncode == 0, r.stderr
    with open(out / "summary.json") as f:
        return json.load(f), out


def test_there_are_inputs_to_compare():
    assert len(BAD) >= 100 and len(EXAMPLES) >= 10


@pytest.mark.parametrize("path", BAD, ids=os.path.basename)
def test_a_bad_file_raises_the_clis_message(path):
    want = cli_error("validate", path)
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.load(path)
    assert str(e.value) == want


def test_a_bad_override_raises_the_clis_message():
    want = cli_error("validate", GOOD, "--set", "controller.gain=[1, 2]")
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.load(GOOD, set={"controller.gain": [1, 2]})
    assert str(e.value) == want
    assert (e.value.file, e.value.line, e.value.column, e.value.key) == ("--set controller.gain=[1, 2]", 1, 1,
                                                                        "controller.gain")


def test_the_error_attributes_point_at_the_value_in_the_file():
    cases = {"bad_enum.yaml": ("controller.allocation", "weighted_pinn"), "wheel_zero.yaml": ("faults.0.wheel", "0"),
             "negative_dt.yaml": ("simulation.dt", "-")}
    for name, (key, text) in cases.items():
        path = os.path.join(ROOT, "tests", "data", "bad", name)
        with pytest.raises(ftcsim.ScenarioError) as e:
            ftcsim.load(path)
        err = e.value
        assert (err.file, err.key) == (path, key)
        with open(path) as f:
            line = f.read().split("\n")[err.line - 1]
        assert line[err.column - 1:].startswith(text), (name, line, err.column)


def test_errors_without_a_line_or_a_key():
    missing = os.path.join(ROOT, "no", "such.yaml")
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.load(missing)
    assert str(e.value) == cli_error("validate", missing)
    assert (e.value.file, e.value.line, e.value.key) == (missing, None, None)
    empty = os.path.join(ROOT, "tests", "data", "bad", "empty.yaml")
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.load(empty)
    assert (e.value.file, e.value.line, e.value.column, e.value.key) == (empty, 1, 1, None)
    assert isinstance(e.value, ValueError)


@pytest.mark.parametrize("path", EXAMPLES, ids=os.path.basename)
def test_run_equals_the_clis_summary_json(tmp_path, path):
    want, _ = cli_summary(tmp_path, path)
    got = ftcsim.run(path)
    assert got.summary == want
    assert got.metrics == want["metrics"] and got.timeseries is None


def read_csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in col] for col in zip(*rows[1:])]


@pytest.mark.parametrize("name,every", [("circle_one_fault_estimated", 7), ("dynamic_circle", 13),
                                        ("setpoint_two_faults_unicycle", 1)])
def test_the_time_series_equals_the_clis_csv_exactly(tmp_path, name, every):
    path = os.path.join(ROOT, "scenarios", "examples", name + ".yaml")
    want, out = cli_summary(tmp_path, path, "--timeseries", "--every", str(every))
    names, cols = read_csv_columns(out / "timeseries.csv")
    got = ftcsim.run(path, timeseries=True, every=every)
    assert got.summary == want
    assert list(got.timeseries) == names
    for n, col in zip(names, cols):
        a = got.timeseries[n]
        assert a.dtype == np.float64 and a.ndim == 1 and a.flags["C_CONTIGUOUS"]
        # to_chars writes the shortest text that reads back to the same double: equality is exact
        assert np.array_equal(a, np.array(col), equal_nan=True), n
    assert got.timeseries["t_s"][-1] == pytest.approx(want["duration_s"], abs=0)


def test_a_dict_and_overrides_give_the_files_results(tmp_path):
    want, _ = cli_summary(tmp_path, CIRCLE, "--set", "controller.gain=2", "--set", "faults.0.health=0.5")
    with open(CIRCLE) as f:
        tree = yaml.safe_load(f)
    got = ftcsim.run(ftcsim.load(tree, set={"controller.gain": 2, "faults.0.health": "0.5"}))
    assert got.summary["scenario"]["file"] == "<dict>"
    want["scenario"]["file"] = "<dict>"
    assert got.summary == want  # the same resolved scenario: the same sha256 too


def test_a_bad_dict_names_the_key():
    with open(CIRCLE) as f:
        tree = yaml.safe_load(f)
    tree["controller"]["allocation"] = "weighted_pinn"
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.load(tree)
    assert e.value.file == "<dict>" and e.value.key == "controller.allocation"
    assert "did you mean 'weighted_pinv'?" in str(e.value)
    with pytest.raises(ftcsim.ScenarioError, match="not plain data"):
        ftcsim.load({"simulation": {"duration": math.inf}})
    with pytest.raises(TypeError):
        ftcsim.load(42)


def test_a_diverged_run_raises_the_clis_message():
    r = cli("run", CIRCLE, "--set", "controller.gain=1e6")
    assert r.returncode == 3
    with pytest.raises(ftcsim.DivergedError) as e:
        ftcsim.run(ftcsim.load(CIRCLE, set={"controller.gain": 1e6}), timeseries=True)
    assert "error: " + str(e.value) + "; nothing was written" == r.stderr.splitlines()[-1]
    assert e.value.step >= 1 and e.value.time_s > 0


def test_warnings_are_the_clis(tmp_path):
    scenario = os.path.join(ROOT, "tests", "data", "good")
    warned = [f for f in sorted(glob.glob(os.path.join(scenario, "*.yaml"))) if open(f).readline().startswith("# warn:")]
    assert warned
    for f in warned:
        r = cli("validate", f)
        lines = [l[len("warning: "):] for l in r.stderr.splitlines() if l.startswith("warning: ")]
        assert ftcsim.load(f).warnings == lines, f


def test_every_must_be_a_positive_integer():
    s = ftcsim.load(CIRCLE)
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError):
            ftcsim.run(s, timeseries=True, every=bad)


def test_the_installed_package_imports_and_runs(tmp_path):
    build = os.environ["FTCSIM_BUILD_DIR"]
    r = subprocess.run(["cmake", "--install", build, "--component", "python", "--prefix", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    site = glob.glob(str(tmp_path / "lib" / "python3.*" / "dist-packages"))
    assert len(site) == 1 and sorted(os.listdir(os.path.join(site[0], "ftcsim")))[0] == "__init__.py"
    code = ("import ftcsim, json; r = ftcsim.run(%r); print(json.dumps([ftcsim.__file__, r.metrics]))" % CIRCLE)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = site[0]
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr
    where, metrics = json.loads(r.stdout)
    assert where.startswith(site[0]) and metrics == ftcsim.run(CIRCLE).metrics


SWEEPS = os.path.join(ROOT, "scenarios", "sweeps")


def cli_sweep(tmp_path, path, *args):
    out = tmp_path / "sweep"
    r = cli("sweep", path, "-q", "--jobs", "2", "--out", str(out), *args)
    assert r.returncode == 0, r.stderr
    groups = out / "groups.csv"
    return (out / "runs.csv").read_text(), groups.read_text() if groups.exists() else None


def check_columns(table, text):
    """Every column of `table` against the CSV text, parsed here on its own: numbers as numbers, the rest as text."""
    rows = list(csv.reader(text.splitlines()))
    assert list(table) == rows[0]
    for i, name in enumerate(rows[0]):
        col, want = table[name], [r[i] for r in rows[1:]]
        assert len(col) == len(want), name
        if col.dtype.kind in "if":
            got = [float(v) for v in col]
            assert all((w == "" and math.isnan(g)) or float(w) == g for g, w in zip(got, want)), name
        else:
            assert list(col) == want, name


def test_a_sweep_equals_the_clis_runs_csv(tmp_path):
    path = os.path.join(SWEEPS, "one_fault_all_wheels.yaml")
    runs, groups = cli_sweep(tmp_path, path)
    got = ftcsim.sweep(path, jobs=2)
    assert got.runs_csv == runs and got.groups is None and groups is None
    assert len(got) == 88
    check_columns(got.runs, runs)
    assert got.runs["case"].dtype == np.int64 and got.runs["rms_pos_m"].dtype == np.float64
    assert got.runs["status"].dtype.kind == "U" and set(got.runs["status"]) == {"ok"}


def test_a_sweeps_batch_modes_are_the_clis(tmp_path):
    # Seeded noisy cases with the health estimated: the batch's noisy path, and groups.csv.
    sweep = {"base": os.path.join(ROOT, "scenarios", "examples", "circle_one_fault_estimated.yaml"),
             "grid": {"controller.gain": [1, 2], "seed": {"count": 3}}}
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps(sweep))
    runs, groups = cli_sweep(tmp_path, str(path), "--set", "simulation.duration=20")
    exact = ftcsim.sweep(sweep, set={"simulation.duration": 20}, jobs=2)
    off = ftcsim.sweep(sweep, set={"simulation.duration": 20}, jobs=2, batch="off")
    assert exact.runs_csv == runs == off.runs_csv and exact.groups_csv == groups == off.groups_csv
    # The fast path's 88 cases: "fast" within 1e-12 of "exact", column by column.
    one = os.path.join(SWEEPS, "one_fault_all_wheels.yaml")
    ex, fast = ftcsim.sweep(one, jobs=2), ftcsim.sweep(one, jobs=2, batch="fast")
    assert list(ex.runs) == list(fast.runs) and fast.runs_csv != ex.runs_csv  # another sin and cos
    for name, col in ex.runs.items():
        if col.dtype.kind == "f":
            assert np.allclose(fast.runs[name], col, rtol=1e-12, atol=0, equal_nan=True), name
        else:
            assert list(fast.runs[name]) == list(col), name
    for bad in ("Exact", "", None, 1):
        with pytest.raises(ValueError):
            ftcsim.sweep(one, batch=bad)


def test_a_seeded_dict_sweep_has_the_clis_groups(tmp_path):
    sweep = {"base": os.path.join(ROOT, "scenarios", "examples", "circle_one_fault_estimated.yaml"),
             "grid": {"controller.gain": [1, 2], "seed": {"count": 3, "first": 5}}}
    path = tmp_path / "s.yaml"
    path.write_text(json.dumps(sweep))
    runs, groups = cli_sweep(tmp_path, str(path), "--set", "simulation.duration=30")
    got = ftcsim.sweep(sweep, set={"simulation.duration": 30}, jobs=1)
    assert got.runs_csv == runs and got.groups_csv == groups
    check_columns(got.runs, runs)
    check_columns(got.groups, groups)
    assert len(got) == 6 and len(got.groups["controller.gain"]) == 2


def test_a_bad_sweep_raises_the_clis_message(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("base: %s\ngrid:\n  controller.gian: [1, 2]\n" % CIRCLE)
    want = cli_error("sweep", str(path), "--dry-run")
    with pytest.raises(ftcsim.ScenarioError) as e:
        ftcsim.sweep(str(path))
    assert str(e.value) == want and e.value.line == 3 and e.value.file == str(path)
    for bad in (0, -2, 1.0, True):
        with pytest.raises(ValueError):
            ftcsim.sweep(str(path), jobs=bad)


def test_ctrl_c_stops_a_sweep(tmp_path):
    code = ("import ftcsim, sys\n"
            "print('started', flush=True)\n"
            "ftcsim.sweep({'base': %r, 'grid': {'controller.gain': [1 + i / 1000 for i in range(1000)]}},\n"
            "             set={'simulation.duration': 600}, jobs=2)\n"
            "print('finished', flush=True)\n" % os.path.join(ROOT, "scenarios", "examples", "circle_one_fault_estimated.yaml"))
    import signal
    import time

    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(ftcsim.__file__))))
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         cwd=str(tmp_path), env=env)
    assert p.stdout.readline() == "started\n"
    time.sleep(2.0)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    stopped_in = time.monotonic() - t0
    assert p.returncode != 0 and "KeyboardInterrupt" in err and "finished" not in out, err
    assert stopped_in < 20, stopped_in  # 1000 cases of 600 s take minutes; the cases in flight take about a second
    assert os.listdir(tmp_path) == []


LIMITS = os.path.join(ROOT, "scenarios", "examples", "circle_one_fault_limits.yaml")


def numbers(tree, path=""):
    """Every number in a JSON tree, by its path."""
    if isinstance(tree, dict):
        for k, v in tree.items():
            yield from numbers(v, f"{path}.{k}")
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            yield from numbers(v, f"{path}.{i}")
    elif isinstance(tree, (int, float)) and not isinstance(tree, bool):
        yield path, float(tree)


def assert_close(got, want, rel, zero=1e-15):
    """Equal to `rel` relative; a value that is rounding noise around zero (a final heading error of 1e-17 rad)
    to `zero` absolute."""
    a, b = dict(numbers(got)), dict(numbers(want))
    assert a.keys() == b.keys()
    for k in a:
        d = abs(a[k] - b[k])
        assert a[k] == b[k] or d <= rel * max(abs(a[k]), abs(b[k])) or d <= zero, (k, a[k], b[k])


@pytest.mark.parametrize("method", ["pinv", "weighted_pinv", "cgi", "wls", "direct", "column_removal"])
def test_the_builtin_through_the_plug_in_path_equals_the_builtin(method):
    s = ftcsim.load(LIMITS, set={"controller.allocation": method})
    want = ftcsim.run(s).summary
    got = ftcsim.run(s, allocator=lambda inp: inp.builtin()).summary
    assert got.pop("plug_ins") == {"allocator": "test_the_builtin_through_the_plug_in_path_equals_the_builtin.<locals>.<lambda>"}
    assert_close(got, want, 1e-12)


def test_the_builtin_without_limits_through_the_plug_in_path():
    # Without limits the built-in runs the linear-map fast path (xi = B H A xi_c per phase); the plug-in runs the
    # general loop (qdot, then the wheels, then B): the same numbers to rounding.
    want = ftcsim.run(CIRCLE).summary
    got = ftcsim.run(CIRCLE, allocator=lambda inp: inp.builtin()).summary
    del got["plug_ins"]
    assert_close(got, want, 1e-12)


def test_a_numpy_pseudo_inverse_equals_weighted_pinv():
    # eq. (11) written independently: (B Hhat)^+ xi_c with LAPACK's SVD instead of Eigen's
    want = ftcsim.run(CIRCLE).summary
    got = ftcsim.run(CIRCLE, allocator=lambda inp: np.linalg.pinv(inp.BH) @ inp.xi_c).summary
    del got["plug_ins"]
    assert_close(got["metrics"], want["metrics"], 1e-9)


def test_the_plug_in_sees_what_the_builtin_receives():
    s = ftcsim.load(LIMITS)
    seen = []

    def record(inp):
        seen.append((inp.k, inp.t_s, inp.xi_c.copy(), inp.BH.copy(), inp.Hhat.copy(), inp.qdot_max.copy(),
                     inp.eta.copy()))
        assert not inp.BH.flags["WRITEABLE"]
        return inp.builtin()

    r = ftcsim.run(s, timeseries=True, allocator=record)
    ts = r.timeseries
    assert [k for k, *_ in seen] == list(range(s.steps + 1))
    dead = s.resolved_yaml.count("wheel: ")  # one fault
    assert dead == 1
    for k in (0, 19999, 20000, 40000, s.steps):
        k_, t, xi_c, BH, Hhat, qmax, eta = seen[k]
        assert t == ts["t_s"][k] and list(xi_c) == [ts["xi_c_u_m_s"][k], ts["xi_c_v_m_s"][k], ts["xi_c_r_rad_s"][k]]
        assert list(eta) == [ts["x_m"][k], ts["y_m"][k], ts["psi_rad"][k]]  # no pose sensor: the true pose
        known = [ts[f"health_known_{w + 1}_{n}"][k] for w, n in enumerate(["front_left", "rear_left", "rear_right", "front_right"])]
        assert list(Hhat) == known
        for w in range(4):
            if known[w] == 0:
                assert not BH[:, w].any() and qmax[w] == 0  # a wheel known dead: no effect, no speed
            else:
                assert BH[:, w].any() and qmax[w] == 10.0  # the example's 10 rad/s limit
    assert seen[0][4].tolist() == [1, 1, 1, 1] and seen[-1][4].tolist().count(0.0) == 1


def test_a_plug_in_that_raises_or_returns_garbage_stops_the_run():
    s = ftcsim.load(LIMITS)

    def raises(inp):
        if inp.k == 1234:
            raise ZeroDivisionError("boom")
        return inp.builtin()

    with pytest.raises(ftcsim.StageError) as e:
        ftcsim.run(s, timeseries=True, allocator=raises)
    assert str(e.value) == (LIMITS + ": the allocator plug-in stopped the run at step 1234 (t = 1.234 s): the callable "
                            "raised ZeroDivisionError: boom")
    assert (e.value.stage, e.value.step, e.value.time_s) == ("allocator", 1234, 1.234)
    assert isinstance(e.value.__cause__, ZeroDivisionError) and e.value.__cause__.__traceback__ is not None
    for fn, what in [(lambda inp: np.zeros(3), "returned shape (3,)"), (lambda inp: np.zeros((4, 1)), "returned shape (4, 1)"),
                     (lambda inp: "abcd", "returned a str"), (lambda inp: None, "returned a NoneType"),
                     (lambda inp: [0, 0, math.nan, 0], "wheel 3 speed is nan"),
                     (lambda inp: np.full(4, -np.inf), "wheel 1 speed is -inf")]:
        with pytest.raises(ftcsim.StageError, match="at step 0 \\(t = 0 s\\): .*" + re.escape(what)):
            ftcsim.run(s, allocator=fn)
    with pytest.raises(TypeError):
        ftcsim.run(s, allocator=42)


def test_a_plug_in_cannot_follow_rk4_with_a_continuous_hold():
    path = os.path.join(ROOT, "scenarios", "examples", "figure_eight_rk4.yaml")
    with pytest.raises(ftcsim.ScenarioError, match="controller.hold: a plug-in stage is called once a step") as e:
        ftcsim.run(path, allocator=lambda inp: inp.builtin())
    assert (e.value.file, e.value.line, e.value.key) == (path, None, "controller.hold")
    got = ftcsim.run(ftcsim.load(path, set={"controller.hold": "zero_order"}), allocator=lambda inp: inp.builtin())
    want = ftcsim.run(ftcsim.load(path, set={"controller.hold": "zero_order"}))
    assert_close(got.metrics, want.metrics, 1e-12)


def run_example(tmp_path, name, *args):
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(ftcsim.__file__))))
    r = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "python", name), *args], capture_output=True,
                       text=True, cwd=ROOT, env=env)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_the_python_examples_run(tmp_path):
    out = run_example(tmp_path, "qp_allocator.py", "--quick")
    rms = [float(re.search(r"rms pos ([0-9.]+) m", line).group(1)) for line in out.splitlines()]
    # both solve the box-constrained least squares of the twist: the same tracking to a few per cent
    assert len(rms) == 2 and abs(rms[1] - rms[0]) <= 0.05 * rms[0]
    # The windowed detector: the onset (20 s) is on a window boundary and the wheel dead, so every window after
    # it estimates ~0 and the alarm comes K windows of W samples later: 3 x 100 x 1 ms = 0.300 s.
    out = run_example(tmp_path, "custom_detector.py", "--quick")
    lines = {}
    for line in out.splitlines():
        m = re.fullmatch(r"(.+?) +detection delay (.+?), false alarms (\d+), rms pose ([0-9.]+) m", line)
        lines[m.group(1)] = m.groups()[1:]
    builtin, mine = lines["CUSUM + RLS (built-in)"], lines["windowed ratio (Python)"]
    assert mine[0] == "0.300 s" and mine[1] == "0" and builtin[1] == "0"
    assert float(builtin[0].split()[0]) < 0.3  # the CUSUM is faster ...
    assert float(builtin[2]) < float(mine[2]) <= 1.2 * float(builtin[2])  # ... and tracks a little better
    png = tmp_path / "e.png"
    assert run_example(tmp_path, "plot_error.py", str(png)) == f"wrote {png}\n"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_benchmark_equals_the_clis_table_and_scores_a_plug_in():
    with open(os.path.join(ROOT, "results", "benchmark", "table.csv"), newline="") as f:
        want = list(csv.DictReader(f))
    cache = {}

    def numpy_pinv(inp):  # eq. (11) in numpy: the plug-in twin of weighted_pinv
        key = inp.Hhat.tobytes()
        if key not in cache:
            cache[key] = np.linalg.pinv(inp.BH)
        return cache[key] @ inp.xi_c

    got = ftcsim.benchmark(allocator=numpy_pinv, name="numpy_pinv")
    builtin = [r for r in got.rows if r["method"] != "numpy_pinv"]
    assert len(builtin) == len(want) == 13 * 6
    for g, w in zip(builtin, want):
        for c, v in w.items():
            where = (w["scenario"], w["method"], c)
            if isinstance(g[c], str):
                assert g[c] == v, where
            elif v == "":
                assert math.isnan(g[c]), where
            else:
                assert float(v) == g[c], where
    mine = {r["scenario"]: r for r in got.rows if r["method"] == "numpy_pinv"}
    twin = {r["scenario"]: r for r in got.rows if r["method"] == "weighted_pinv"}
    assert len(mine) == 13
    for s in mine:
        # LAPACK's SVD and Eigen's differ in the last bits; line of sight on a side pair (the heading aims the
        # one axis the pair can drive) amplifies that to about 3e-6, every other scenario stays below 1e-11
        rel = 1e-5 if s == "06_side_pair" else 1e-10
        assert abs(mine[s]["rms_pose_m"] - twin[s]["rms_pose_m"]) <= rel * twin[s]["rms_pose_m"], s
    assert got.scores["numpy_pinv"]["score"] == pytest.approx(got.scores["weighted_pinv"]["score"], rel=1e-5)
    assert got.table["rms_pose_m"].dtype == np.float64 and len(got.table["method"]) == 13 * 7
    with pytest.raises(ValueError):
        ftcsim.benchmark(allocator=numpy_pinv, name="wls")
    assert ftcsim.benchmark(methods=["pinv"], scenarios=os.path.join(ROOT, "scenarios", "benchmark")).scores["pinv"] == \
        {"score": 1.0, "worst": 1.0, "worst_scenario": "01_no_fault", "wins": 13, "scenarios": 13}


def test_the_benchmark_score_formula():
    from ftcsim import benchmark_score as bs

    def row(s, m, pose, status="ok"):
        return {"scenario": s, "method": m, "status": status, "rms_pose_m": pose}

    rows = [row("s1", "a", 1.0), row("s1", "b", 2.0), row("s2", "a", 4.0), row("s2", "b", 1.0),
            row("s1", "c", 0.5), row("s2", "c", 1.0, "diverged")]
    got = bs.scores(rows, reference=["a", "b"])
    # ratios to the best of a and b: a 1 and 4, b 2 and 1; the geometric means sqrt(4) and sqrt(2)
    assert got["a"] == {"score": 2.0, "worst": 4.0, "worst_scenario": "s2", "wins": 1, "scenarios": 2}
    assert got["b"]["score"] == pytest.approx(math.sqrt(2), rel=1e-15) and got["b"]["wins"] == 1
    assert got["c"]["score"] == math.inf and got["c"]["wins"] == 1  # beats the references in s1, diverges in s2
    with pytest.raises(ValueError, match="no reference method \\(a\\) ran to the end in s3"):
        bs.scores(rows + [row("s3", "a", 1.0, "diverged")], reference=["a"])


def test_what_a_plug_in_keeps_stays_valid_after_the_run():
    kept = {}

    def keep(inp):
        kept["inp"], kept["BH"] = inp, inp.BH  # no copy: the arrays own their memory
        return inp.builtin()

    s = ftcsim.load(LIMITS)
    ftcsim.run(s, allocator=keep)
    import gc

    gc.collect()
    assert kept["inp"].k == s.steps and kept["BH"].shape == (3, 4) and not kept["BH"][:, 0].any()  # front_left dead
    with pytest.raises(ValueError, match="only during the allocator's call"):
        kept["inp"].builtin()
    with pytest.raises(ValueError):
        kept["BH"][0, 0] = 1.0  # read-only


def test_ctrl_c_in_a_plug_in_stops_the_run_with_keyboard_interrupt():
    def interrupted(inp):
        if inp.k == 10:
            raise KeyboardInterrupt
        return inp.builtin()

    with pytest.raises(KeyboardInterrupt):
        ftcsim.run(LIMITS, allocator=interrupted)
