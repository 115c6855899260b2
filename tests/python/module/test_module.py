"""The Python module against the CLI: the same messages for bad input, the same summary.json and time series for
every shipped example. Run by ctest with FTCSIM_BIN (the CLI) and PYTHONPATH (build/python) set."""
import csv
import glob
import json
import math
import os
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
