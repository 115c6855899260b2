"""ftcsim from Python: load a scenario with the CLI's reader and checks, run it, get its summary and time series.

The API and its contract are in docs/python.md. Everything is computed by the same C++ code as `ftcsim run`:
`run(load(path)).summary` equals the summary.json that `ftcsim run path --out DIR` writes.
"""
import json
import os
import re

from . import _ftcsim

__all__ = ["ScenarioError", "DivergedError", "Scenario", "Result", "load", "run", "__version__"]
__version__ = _ftcsim.version


class ScenarioError(ValueError):
    """Bad input: str(e) is exactly the CLI's message after "error: " ("FILE:LINE:COL: KEY: what (got ...;
    expected ...)"). file, line, column and key are parsed from it and are None where it has none: an unreadable
    file has no line, an empty one no key. file is the file the location is in: the scenario, a CSV it names, or
    "--set KEY=VALUE" for an override."""

    _located = re.compile(r"(.*?):(\d+):(\d+): (?:([^\s:]+): )?", re.S)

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


class DivergedError(RuntimeError):
    """The run diverged: position error beyond 1e6 m or a non-finite state. str(e) is the CLI's message; step and
    time_s say where. As with the CLI, there is no result."""

    def __init__(self, message, step, time_s):
        super().__init__(message)
        self.step, self.time_s = step, time_s


_ftcsim._set_error_classes(ScenarioError, DivergedError)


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


def load(scenario, set=None):
    """Reads and checks a scenario: a path (str or os.PathLike; "-" is standard input) or a dict with the file's
    structure. set: overrides as the CLI's --set, {"controller.gain": 2}. Raises ScenarioError."""
    sets = _set_lines(set)
    if isinstance(scenario, dict):
        source = "<dict>"
        try:
            text = json.dumps(scenario, allow_nan=False, indent=1)  # JSON is YAML; one key a line
        except (TypeError, ValueError) as e:
            raise ScenarioError(f"{source}: the scenario is not plain data: {e}") from None
        call = lambda: _ftcsim.load_text(text, source, sets)
    elif isinstance(scenario, (str, os.PathLike)):
        source = os.fspath(scenario)
        source = "<stdin>" if source == "-" else source
        call = lambda: _ftcsim.load_file(os.fspath(scenario), sets)
    else:
        raise TypeError(f"load: expected a path or a dict, got {type(scenario).__name__}")
    try:
        return Scenario(call())
    except ScenarioError as e:
        e._locate(source)
        raise


def run(scenario, timeseries=False, every=1):
    """Runs a scenario (a Scenario, or anything load() takes) and returns a Result. every: with timeseries, keep
    samples 0, every, 2 every, ... and the last, as the CLI's --every. The GIL is released while it runs."""
    if not isinstance(scenario, Scenario):
        scenario = load(scenario)
    if isinstance(every, bool) or not isinstance(every, int) or every < 1:
        raise ValueError(f"every: expected an integer >= 1, got {every!r}")
    text, names, columns = _ftcsim.run(scenario._p, bool(timeseries), every)
    return Result(json.loads(text), names, columns)
