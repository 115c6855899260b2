"""ftcsim from Python: load a scenario with the CLI's reader and checks, run it, get its summary and time series.

The API and its contract are in docs/python.md. Everything is computed by the same C++ code as `ftcsim run`:
`run(load(path)).summary` equals the summary.json that `ftcsim run path --out DIR` writes.
"""
import csv
import io
import json
import os
import re

import numpy as np

from . import _ftcsim

__all__ = ["ScenarioError", "DivergedError", "StageError", "AllocatorInput", "ControllerInput", "EstimatorInput", "Scenario", "Result", "SweepResult",
           "BenchmarkResult", "Simulator", "Observation", "load", "run", "sweep", "benchmark",
           "__version__"]
__version__ = _ftcsim.version


class ScenarioError(ValueError):
    """Bad input: str(e) is exactly the CLI's message after "error: " ("FILE:LINE:COL: KEY: what (got ...;
    expected ...)"). file, line, column and key are parsed from it and are None where it has none: an unreadable
    file has no line, an empty one no key. file is the file the location is in: the scenario, a CSV it names, or
    "--set KEY=VALUE" for an override."""

    _located = re.compile(r"(.*?):(\d+):(\d+): (?:([^\s:]+): )?", re.S)
    _unlocated_key = re.compile(r" ([a-z_]+(?:\.[a-z0-9_]+)+): ")

    def __init__(self, message):
        super().__init__(message)
        self.message = message
        self.file = self.line = self.column = self.key = None

    def _locate(self, source):
        m = self._located.match(self.message)
        if m:
            self.file, self.line, self.column, self.key = m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)
        elif self.message.startswith(source + ":"):
            self.file = source
            k = self._unlocated_key.match(self.message, len(source) + 1)  # "FILE: KEY: what", no line
            self.key = k.group(1) if k else None


class DivergedError(RuntimeError):
    """The run diverged: position error beyond 1e6 m or a non-finite state. str(e) is the CLI's message; step and
    time_s say where. As with the CLI, there is no result."""

    def __init__(self, message, step, time_s):
        super().__init__(message)
        self.step, self.time_s = step, time_s


class StageError(RuntimeError):
    """A plug-in stage raised, or returned something unusable (a wrong shape, NaN): the run stopped. str(e) names
    the stage, the step and the time; stage, step and time_s carry them, and __cause__ is the callable's own
    exception when it raised one. As with any failed run, there is no result."""

    def __init__(self, message, stage, step, time_s):
        super().__init__(message)
        self.stage, self.step, self.time_s = stage, step, time_s


_ftcsim._set_error_classes(ScenarioError, DivergedError, StageError)
AllocatorInput = _ftcsim.AllocatorInput
ControllerInput = _ftcsim.ControllerInput
EstimatorInput = _ftcsim.EstimatorInput


class Scenario:
    """A scenario read and checked as `ftcsim run` reads it. Immutable; run it with run()."""

    def __init__(self, prepared):
        self._p = prepared

    name = property(lambda self: self._p.name)
    file = property(lambda self: self._p.file, doc="the path given, or '<dict>'")
    steps = property(lambda self: self._p.steps, doc="number of steps N")
    dt_s = property(lambda self: self._p.dt_s, doc="the fixed step [s]")
    sha256 = property(lambda self: self._p.sha256, doc="of resolved_yaml, as summary.json's scenario.sha256")
    resolved_yaml = property(lambda self: self._p.resolved_yaml, doc="scenario.resolved.yaml's text")
    warnings = property(lambda self: list(self._p.warnings), doc="the CLI's warning lines, without 'warning: '")

    def __repr__(self):
        return f"<ftcsim.Scenario {self.name!r} from {self.file!r}: {self.steps} steps of {self.dt_s} s>"


class Result:
    """What one run gives: summary (the dict summary.json holds), metrics (its "metrics"), and, with
    timeseries=True, timeseries: a dict from timeseries.csv's column names to 1-D float64 numpy arrays."""

    def __init__(self, summary, names, columns):
        self.summary = summary
        self.metrics = summary["metrics"]
        self.timeseries = None if names is None else dict(zip(names, columns))
        self._columns = columns

    def to_pandas(self):
        """The time series as a pandas DataFrame (needs pandas, and run(..., timeseries=True))."""
        if self.timeseries is None:
            raise ValueError("to_pandas: no time series; run with timeseries=True")
        import pandas  # only here: pandas is optional

        return pandas.DataFrame(self.timeseries)

    def __repr__(self):
        rms = self.metrics["rms"]
        return f"<ftcsim.Result {self.summary['scenario']['name']!r}: rms pos {rms['pos']} m, pose {rms['pose']} m>"


def _set_lines(set):
    """{key: value} as the CLI's --set KEY=VALUE; a value that is not a string is written as JSON (a YAML subset)."""
    if set is None:
        return []
    if not isinstance(set, dict):
        raise TypeError(f"set: expected a dict of key -> value, got {type(set).__name__}")
    return [f"{k}={v if isinstance(v, str) else json.dumps(v)}" for k, v in set.items()]


def _source(what, value):
    """(source name, path or None, text or None) of a path or a dict, as load() and sweep() take them."""
    if isinstance(value, dict):
        try:
            text = json.dumps(value, allow_nan=False, indent=1)  # JSON is YAML; one key a line
        except (TypeError, ValueError) as e:
            raise ScenarioError(f"<dict>: the {what} is not plain data: {e}") from None
        return "<dict>", None, text
    if isinstance(value, (str, os.PathLike)):
        path = os.fspath(value)
        return ("<stdin>" if path == "-" else path), path, None
    raise TypeError(f"expected a path or a dict, got {type(value).__name__}")


def load(scenario, set=None):
    """Reads and checks a scenario: a path (str or os.PathLike; "-" is standard input) or a dict with the file's
    structure. set: overrides as the CLI's --set, {"controller.gain": 2}. Raises ScenarioError."""
    sets = _set_lines(set)
    source, path, text = _source("scenario", scenario)
    call = (lambda: _ftcsim.load_file(path, sets)) if text is None else (lambda: _ftcsim.load_text(text, source, sets))
    try:
        return Scenario(call())
    except ScenarioError as e:
        e._locate(source)
        raise


def _name(fn):
    return getattr(fn, "__qualname__", type(fn).__name__)


def run(scenario, timeseries=False, every=1, allocator=None, controller=None, estimator=None):
    """Runs a scenario (a Scenario, or anything load() takes) and returns a Result. every: with timeseries, keep
    samples 0, every, 2 every, ... and the last, as the CLI's --every. The GIL is released while it runs.

    Plug-in stages (docs/python.md, "Plug-in stages"), each a callable f(inp) called at every step in place of
    the built-in stage:
    allocator(AllocatorInput) -> 4 wheel speeds [rad/s];
    controller(ControllerInput) -> the twist command [u m/s, v m/s, r rad/s], body frame;
    estimator(EstimatorInput) -> the known health of the 4 wheels, each in 0..1 (needs controller.health:
    estimated). Raises StageError when one raises or returns a wrong shape or an unusable number."""
    if not isinstance(scenario, Scenario):
        scenario = load(scenario)
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ValueError(f"every: expected an integer >= 1, got {every!r}")
    stages = {"allocator": allocator, "controller": controller, "estimator": estimator}
    for what, fn in stages.items():
        if fn is not None and not callable(fn):
            raise TypeError(f"{what}: expected a callable, got {type(fn).__name__}")
    plugs = [None if fn is None else make(fn) for fn, make in
             zip(stages.values(), (_ftcsim.PyAllocator, _ftcsim.PyController, _ftcsim.PyEstimator))]
    try:
        text, names, columns = _ftcsim.run(scenario._p, bool(timeseries), every, *plugs)
    except ScenarioError as e:  # a scenario the plug-in cannot run in
        e._locate(scenario.file)
        raise
    summary = json.loads(text)
    plugged = {what: _name(fn) for what, fn in stages.items() if fn is not None}
    if plugged:
        summary["plug_ins"] = plugged
    return Result(summary, names, columns)


class Observation:
    """What a Simulator gives after reset() and step(): sample k, before the wheel speeds of the step from t_k.
    One case: ints, floats, bools and 1-D arrays; a batch: arrays with the lane first (docs/python.md,
    "Simulator"). Each observation has arrays of its own: a later step does not rewrite them."""

    __slots__ = ("k", "t_s", "eta", "eta_meas", "eta_d", "H", "Hhat", "omega", "omega_meas", "done", "diverged")

    def __init__(self, arrays, single):
        for name in self.__slots__:
            v = arrays[name]
            setattr(self, name, v[0] if single else v)
        if single:
            self.k, self.t_s, self.done, self.diverged = int(self.k), float(self.t_s), bool(self.done), bool(self.diverged)

    def __repr__(self):
        return f"<ftcsim.Observation k={self.k!r} t_s={self.t_s!r} done={self.done!r}>"


def _seed(value, what="seed"):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= int(value) < 2 ** 64:
        raise ValueError(f"{what}: expected an integer in [0, 2^64), got {value!r}")
    return int(value)


class Simulator:
    """A scenario stepped one sample at a time with your wheel speeds in place of its controller and allocator:
    the motors and limits, the plant, the sensors, the estimator and the metrics are the run's (docs/python.md,
    "Simulator"). batch=None: one case; batch=N: N lanes of it stepped together in one call, the interpreter lock
    released. A new Simulator is at k = 0, as after reset()."""

    def __init__(self, scenario, batch=None, set=None):
        if isinstance(scenario, Scenario):
            if set is not None:
                raise TypeError("set: give the overrides to load(), or pass a path or dict here")
        else:
            scenario = load(scenario, set=set)
        if batch is not None and (isinstance(batch, bool) or not isinstance(batch, int) or batch < 1):
            raise ValueError(f"batch: expected None or an integer >= 1, got {batch!r}")
        self.scenario, self.batch = scenario, batch
        self._done = False  # one case: the last observation's done
        try:
            self._sim = _ftcsim.Simulator(scenario._p, 1 if batch is None else batch)
        except ScenarioError as e:  # a scenario that cannot take commands (RK4 with a continuous hold)
            e._locate(scenario.file)
            raise

    steps = property(lambda self: self.scenario.steps, doc="number of steps N: the run is over at k = N")
    dt_s = property(lambda self: self.scenario.dt_s, doc="the fixed step [s]")

    def reset(self, seed=None, lanes=None):
        """Back to t = 0 and returns the Observation. seed: the random streams (encoders, pose, currents) as
        simulation.seed; None is the scenario's. A batch takes None (every lane the scenario's seed) or a
        sequence of one seed per lane; with lanes (a sequence of lane indices) only those lanes restart, with
        one seed each (or None), and the others go on."""
        if lanes is not None and self.batch is None:
            raise ValueError("lanes: only a batch has lanes")
        which = list(range(1 if self.batch is None else self.batch)) if lanes is None else [int(i) for i in lanes]
        n = len(which)
        if seed is None:
            seeds = [self.scenario._p.seed] * n
        elif self.batch is None:
            seeds = [_seed(seed)]
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            raise TypeError(f"seed: a batch takes one seed per lane, a sequence of {n}; "
                            f"for example range({int(seed)}, {int(seed)} + {n})")
        else:
            seeds = [_seed(s, f"seed[{i}]") for i, s in enumerate(seed)]
        try:
            return self._observed(self._sim.reset(which, seeds))
        except ScenarioError as e:
            e._locate(self.scenario.file)
            raise

    def step(self, wheel_speeds):
        """Commands the wheel speeds qdot [rad/s] (wheel order 1..4; shape (4,), or (batch, 4)) over the step
        from t_k to t_k+1, and returns the Observation at k + 1. Reaching k = N, the final sample is taken with
        the same speeds and done is True. A lane that is done is not stepped again (a batch goes on with the
        others; one case raises). Non-finite speeds raise ValueError and move nothing."""
        q = np.asarray(wheel_speeds, dtype=np.float64)
        if self.batch is None:
            if q.shape != (4,):
                raise ValueError(f"wheel_speeds: expected shape (4,) [rad/s], got {q.shape}")
            if self._done:
                raise RuntimeError("step: the run is over; reset() starts it again")
            q = q.reshape(1, 4)
        return self._observed(self._sim.step(q))

    def observe(self):
        """The current Observation, without stepping."""
        return self._observed(self._sim.observe())

    def _observed(self, arrays):
        obs = Observation(arrays, self.batch is None)
        if self.batch is None:
            self._done = obs.done
        return obs

    def summary(self, lane=None):
        """The dict summary.json holds for this run (a batch: of lane `lane`), once it is over; "plug_ins" says
        the wheel speeds came from Simulator.step. Raises DivergedError for a run that diverged."""
        if self.batch is None:
            if lane not in (None, 0):
                raise ValueError("lane: one case has lane 0 only")
            lane = 0
        elif isinstance(lane, bool) or not isinstance(lane, (int, np.integer)):
            raise TypeError(f"lane: a batch needs the lane, an integer in [0, {self.batch}), got {lane!r}")
        summary = json.loads(self._sim.summary(int(lane)))
        summary["plug_ins"] = {"allocator": "Simulator.step"}
        return summary

    def __repr__(self):
        what = "one case" if self.batch is None else f"{self.batch} lanes"
        return f"<ftcsim.Simulator {self.scenario.name!r}: {what}, {self.steps} steps of {self.dt_s} s>"


def _column(values):
    """A runs.csv column as numpy: int64 when every field is an integer, float64 when every field is a number or
    empty (NaN) and one at least is a number, else str."""
    if all(v == "" for v in values):
        return np.array(values, dtype=str)
    if values and all(re.fullmatch(r"-?[0-9]+", v) for v in values):
        try:
            return np.array([int(v) for v in values], dtype=np.int64)
        except OverflowError:
            pass
    try:
        return np.array([float(v) if v != "" else np.nan for v in values], dtype=np.float64)
    except ValueError:
        return np.array(values, dtype=str)


def _table(text):
    rows = list(csv.reader(io.StringIO(text, newline="")))
    header, body = rows[0], rows[1:]
    return {name: _column([r[i] for r in body]) for i, name in enumerate(header)}


class SweepResult:
    """What a sweep gives: runs, runs.csv as a dict from column name to numpy array (the same rows and columns;
    int64 where every field is an integer, float64 where every field is a number or empty (as NaN) and one at
    least is a number, else str);
    groups, groups.csv alike when the sweep varies simulation.seed, else None; runs_csv and groups_csv, the files'
    exact text; warnings, the sweep's own warning lines."""

    def __init__(self, runs_csv, groups_csv, warnings):
        self.runs_csv, self.groups_csv, self.warnings = runs_csv, groups_csv, warnings
        self.runs = _table(runs_csv)
        self.groups = None if groups_csv is None else _table(groups_csv)

    def to_pandas(self, table="runs"):
        """runs (or groups) as a pandas DataFrame, read from the CSV text as pandas reads runs.csv."""
        import pandas  # only here: pandas is optional

        text = {"runs": self.runs_csv, "groups": self.groups_csv}[table]
        if text is None:
            raise ValueError("to_pandas: this sweep has no groups (it does not vary simulation.seed)")
        return pandas.read_csv(io.StringIO(text))

    def __len__(self):
        return len(next(iter(self.runs.values()))) if self.runs else 0

    def __repr__(self):
        return f"<ftcsim.SweepResult: {len(self)} cases, {len(self.runs)} columns>"


def sweep(sweep_file, set=None, jobs=None, batch="exact"):
    """Runs every case of a sweep (a path or a dict with the sweep file's structure; docs/sweep-format.md) on
    `jobs` C++ threads (default: all cores) with the interpreter lock released, and returns a SweepResult equal
    to what `ftcsim sweep --out DIR` writes into runs.csv and groups.csv. `batch` is `ftcsim sweep --batch`:
    "exact" (cases stepped together in SIMD lanes, every row as one at a time), "fast" (the same with a
    polynomial sin and cos, every figure within 1e-12 relative) or "off" (one case at a time). Ctrl-C stops it:
    the cases in flight finish, nothing is returned, and KeyboardInterrupt propagates."""
    sets = _set_lines(set)
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise ValueError(f"jobs: expected an integer >= 1 or None, got {jobs!r}")
    if not isinstance(batch, str) or batch not in ("exact", "fast", "off"):
        raise ValueError(f"batch: expected 'exact', 'fast' or 'off', got {batch!r}")
    source, path, text = _source("sweep", sweep_file)
    try:
        job = (_ftcsim.sweep_file(path, sets, jobs or 0, batch) if text is None
               else _ftcsim.sweep_text(text, source, sets, jobs or 0, batch))
    except ScenarioError as e:
        e._locate(source)
        raise
    try:
        while not job.wait(0.1):  # short waits: Python handles SIGINT between them
            pass
    except KeyboardInterrupt:
        job.cancel()
        job.wait(-1)
        raise
    runs_csv, groups_csv = job.result()
    return SweepResult(runs_csv, groups_csv, list(job.warnings))


BENCHMARK_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenarios", "benchmark")


def _benchmark_dir():
    """scenarios/benchmark/ of the source tree this package was built from, or of an installed copy."""
    for d in (_ftcsim.benchmark_dir, BENCHMARK_DIR):
        if d and os.path.isdir(d):
            return d
    raise FileNotFoundError("the benchmark scenarios (scenarios/benchmark/) are not found; pass scenarios=DIR")


class BenchmarkResult:
    """table: one row per scenario and method (docs/python.md, "The benchmark") as a dict of numpy columns, the
    columns of results/benchmark/table.csv; scores: per method, its score, worst ratio and its scenario, and the
    number of scenarios where it is the best (see benchmark_score.scores); rows: the table as a list of dicts."""

    def __init__(self, rows, scores):
        from . import benchmark_score as bs

        self.rows, self.scores = rows, scores
        self.table = {c: np.array([r[c] for r in rows]) for c in bs.NAMES}

    def to_pandas(self):
        import pandas

        return pandas.DataFrame(self.rows)

    def __repr__(self):
        return "<ftcsim.BenchmarkResult: " + ", ".join(f"{m} {v['score']:.4g}" for m, v in self.scores.items()) + ">"


def benchmark(allocator=None, name=None, methods=None, scenarios=None, controller=None, estimator=None):
    """Runs the fault-tolerance benchmark: every scenario of scenarios/benchmark/ (or of `scenarios`, a directory)
    with each built-in allocation method in `methods` (default all), and with your plug-ins as run() takes them
    (allocator, controller, estimator; any together), named `name` (default the first one's __qualname__).
    An estimator runs only in the scenarios that estimate the health (controller.health: estimated); its row
    is left out of the others. Returns a BenchmarkResult; every ratio is to the best built-in method of
    `methods` in that scenario."""
    from . import benchmark_score as bs

    methods = list(bs.METHODS if methods is None else methods)
    suite = scenarios or _benchmark_dir()
    files = sorted(f for f in os.listdir(suite) if f.endswith(".yaml"))
    if not files:
        raise FileNotFoundError(f"{suite}: no scenario (*.yaml)")
    plugs = {"allocator": allocator, "controller": controller, "estimator": estimator}
    given = [fn for fn in plugs.values() if fn is not None]
    label = name or (_name(given[0]) if given else None)
    if label is not None and label in methods:
        raise ValueError(f"name: {label!r} is a built-in method's name; pass another name=")

    def figures(n, m, stages):
        try:
            s = {} if m is None else {"controller.allocation": m}
            summary = run(load(os.path.join(suite, n + ".yaml"), set=s), **stages).summary
        except DivergedError:
            summary = None
        return bs.figures(n, label if m is None else m, summary)

    rows = []
    for f in files:
        n = f[:-5]
        rows += [figures(n, m, {}) for m in methods]
        if given:
            try:
                rows.append(figures(n, None, plugs))
            except ScenarioError as e:
                if not (estimator is not None and e.key == "controller.health"):
                    raise
    return BenchmarkResult(rows, bs.scores(rows, reference=methods))
