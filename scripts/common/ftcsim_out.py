"""What the scripts that read ftcsim's outputs share: the names (wheel order of eq. 2, the wheel pairs of the
two-fault study, the case directories of `ftcsim sweep --per-run`), reading runs.csv / runs.jsonl / summaries,
the number formats of the generated tables, atomic writes, and the generated blocks of README.md and docs/.
Tested by tests/python/test_ftcsim_out.py."""
import csv
import fcntl
import json
import math
import os
import shutil
import sys
import tempfile

WHEELS = ["front_left", "rear_left", "rear_right", "front_right"]  # wheel numbers 1..4
PAIRS = ["front", "rear", "left", "right", "primary_diagonal", "secondary_diagonal"]
# Figures and reports draw a wheel's delivered speed beside its command when the two differ by more than this.
DELIVERED_DIFFERS_rad_s = 1e-9
END = "<!-- END GENERATED -->"


def begin_marker(script):
    """The line that opens the block `script` (a path under the repository, e.g. scripts/fdi/report.py) writes."""
    return f"<!-- BEGIN GENERATED: {script} -->"


def case_dir(sweep_dir, case):
    """DIR/cases/NNNNNN of `ftcsim sweep --per-run --out DIR`."""
    return os.path.join(sweep_dir, "cases", f"{int(case):06d}")


# --- reading ---
def read_rows(path):
    """The rows of a CSV file (runs.csv, groups.csv, a table) as dicts of strings."""
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def read_jsonl(path):
    """The objects of a JSON-lines file (runs.jsonl), one per line."""
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f]


# --- numbers ---
def number(x):
    """A CSV field as a float; an empty field (no value) is NaN."""
    return float(x) if x not in ("", None) else math.nan


def shortest(x):
    """Shortest text that reads back as the same float (as ftcsim writes)."""
    return repr(float(x))


def sig(x, digits=4):
    """`digits` significant digits, %g style; "" for no value (None or NaN)."""
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}g}"


def percentile(xs, p):
    """numpy's default percentile (linear between closest ranks), as groups.csv computes it; p in [0, 1]."""
    xs = sorted(xs)
    h = (len(xs) - 1) * p
    lo = math.floor(h)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (h - lo) * (xs[hi] - xs[lo])


# --- writing ---
def _temporary(path, newline=None):
    """A new file beside `path` (.NAME.tmp.XXXXXX, created with O_EXCL: never an existing file or link)."""
    d, name = os.path.split(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.tmp.", dir=d or ".")
    os.fchmod(fd, 0o644)
    return tmp, os.fdopen(fd, "w", encoding="utf-8", newline=newline)


def write_text(path, text):
    """Writes `text` to path atomically (a temporary file beside it, then a rename)."""
    tmp, f = _temporary(path, newline="\n")
    try:
        with f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp) if os.path.exists(tmp) else None
        raise


def write_csv(path, rows, header=None):
    """Writes the lists `rows` (after `header`, if given) as CSV with \\n line ends, atomically."""
    tmp, f = _temporary(path, newline="")
    try:
        with f:
            w = csv.writer(f, lineterminator="\n")
            if header is not None:
                w.writerow(header)
            w.writerows(rows)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp) if os.path.exists(tmp) else None
        raise


# --- output directories (docs/robustness.md "Output directories") ---
MARKER = ".ftcsim"
OLD_SET = ".ftcsim-old"


class OutputDirError(Exception):
    """A directory ftcsim may not write into (exit 2), with the reason."""


class OutputDir:
    """The C++ side's OutputDir (src/io/output/output_dir.cpp) for the scripts' outputs: the marker DIR/.ftcsim,
    an exclusive lock, a staging directory and a publish that is all or nothing. `names`: every name this kind
    writes at the top of DIR; `shape(path, name)` says whether an existing entry is one ftcsim wrote."""

    def __init__(self, path, kind, names, shape, force=False):
        self.dir, self.kind, self.names, self.published = path, kind, list(names), False
        self.staging = os.path.join(path, f".{kind}-partial")
        self.created = not os.path.lexists(path)
        if self.created:
            os.makedirs(path)
        elif not os.path.isdir(path):
            raise OutputDirError(f"--out {path}: a file of that name exists; expected a directory")
        self.fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(self.fd)
            raise OutputDirError(f"--out {path}: another ftcsim process is writing into this directory (its lock is "
                                 "held); wait for it or choose another --out")
        try:
            self._claim(shape, force)
        except BaseException:
            os.close(self.fd)
            if self.created:
                os.rmdir(path) if not os.listdir(path) else None
            raise

    def _claim(self, shape, force):
        marker = os.path.join(self.dir, MARKER)
        entries = sorted(e for e in os.listdir(self.dir) if not (e.startswith(MARKER + ".tmp.")))
        self.fresh = False
        if os.path.lexists(marker):
            m = self._read_marker(marker)
            if m["ftcsim_output"] != self.kind:
                raise OutputDirError(f"--out {self.dir} holds ftcsim's {m['ftcsim_output']} output ({marker}); a "
                                     f"{self.kind} writes only into an empty directory or one holding a {self.kind}: "
                                     "choose another --out")
            if "publishing" in m:
                self._undo(m["publishing"]["old"], m["publishing"]["new"])
                self._write_marker(m["publishing"]["old"])
                m["files"] = m["publishing"]["old"]
            self.files = m["files"]
            shutil.rmtree(os.path.join(self.dir, OLD_SET), ignore_errors=True)
        elif not entries:
            self.files, self.fresh = [], True
        elif not force:
            shown = ", ".join(entries[:6]) + (f", ... ({len(entries)} in all)" if len(entries) > 6 else "")
            raise OutputDirError(
                f"--out {self.dir} is not empty (it holds {shown}) and has no ftcsim marker ({marker}): ftcsim writes "
                "only into a new or empty directory, or one it wrote itself, so that it never replaces a file of "
                f"yours. Choose another --out, or add --force to replace only the names a {self.kind} writes "
                f"({', '.join(self.names)}) and keep the rest")
        else:
            self.files = []
        self.adopted = []
        for n in self.names:
            if n not in self.files and os.path.lexists(os.path.join(self.dir, n)):
                if not force:
                    raise OutputDirError(f"{os.path.join(self.dir, n)}: not written by ftcsim ({marker} does not list "
                                         f"it), and a {self.kind} writes that name: move it out, choose another --out, "
                                         "or add --force to replace it")
                self.adopted.append(n)
                self.files.append(n)
        for n in self.files:
            p = os.path.join(self.dir, n)
            bad = os.path.lexists(p) and shape(p, n)
            if bad:
                raise OutputDirError(f"{bad}: not a file ftcsim wrote, yet {p} is ftcsim's and a new {self.kind} "
                                     f"replaces it: move it out of {self.dir}, or choose another --out")
        if self.fresh or self.adopted or not os.path.lexists(marker):
            self._write_marker(self.files)

    def _read_marker(self, marker):
        def bad(why):
            return OutputDirError(f"{marker}: not ftcsim's marker of an output directory ({why}); ftcsim writes only "
                                  "into directories it marked itself: choose another --out")
        if not os.path.isfile(marker) or os.path.islink(marker):
            raise bad("not a regular file")
        if os.path.getsize(marker) > MAX_MARKER_BYTES:
            raise bad(f"larger than {MAX_MARKER_BYTES} bytes")
        try:
            with open(marker, encoding="utf-8") as f:
                m = json.load(f)
        except (ValueError, UnicodeDecodeError):
            raise bad("not valid JSON")
        if not isinstance(m, dict) or not isinstance(m.get("ftcsim_output"), str) or "files" not in m:
            raise bad("expected the keys ftcsim_output and files")
        if m["ftcsim_output"] != self.kind:
            return m
        lists = [("files", m["files"])]
        if "publishing" in m:
            p = m["publishing"]
            if not isinstance(p, dict) or "old" not in p or "new" not in p:
                raise bad("publishing needs old and new")
            lists += [("publishing.old", p["old"]), ("publishing.new", p["new"])]
        for key, names in lists:
            if not isinstance(names, list):
                raise bad(f"{key} is not a list")
            for n in names:
                if n not in self.names:
                    raise bad(f"{key} lists {json.dumps(n)}, not a name ftcsim writes in a {self.kind} directory")
        return m

    def _write_marker(self, files, new=None):
        m = {"ftcsim_output": self.kind, "files": list(files)}
        if new is not None:
            m["publishing"] = {"old": list(files), "new": list(new)}
        write_text(os.path.join(self.dir, MARKER), json.dumps(m, indent=1) + "\n")

    def _undo(self, old_files, new_files):
        old = os.path.join(self.dir, OLD_SET)
        os.makedirs(self.staging, exist_ok=True)
        for n in reversed(new_files):
            if not os.path.lexists(os.path.join(self.staging, n)) and os.path.lexists(os.path.join(self.dir, n)):
                os.rename(os.path.join(self.dir, n), os.path.join(self.staging, n))
        for n in old_files:
            if os.path.lexists(os.path.join(old, n)) and not os.path.lexists(os.path.join(self.dir, n)):
                os.rename(os.path.join(old, n), os.path.join(self.dir, n))
        if os.path.isdir(old) and not os.listdir(old):
            os.rmdir(old)

    def fresh_staging(self):
        shutil.rmtree(self.staging, ignore_errors=True)
        os.makedirs(self.staging)
        return self.staging

    def publish(self, names):
        """Replaces the marker's set with `names` from staging, in this order, all or nothing."""
        incoming = [n for n in names if os.path.lexists(os.path.join(self.staging, n))]
        outgoing, old = list(self.files), os.path.join(self.dir, OLD_SET)
        shutil.rmtree(old, ignore_errors=True)
        self._write_marker(outgoing, incoming)
        try:
            os.makedirs(old)
            for n in outgoing:
                if os.path.lexists(os.path.join(self.dir, n)):
                    os.rename(os.path.join(self.dir, n), os.path.join(old, n))
            for n in incoming:
                if os.path.lexists(os.path.join(self.dir, n)):
                    raise OSError(f"{os.path.join(self.dir, n)} appeared during the publish; it is kept")
                os.rename(os.path.join(self.staging, n), os.path.join(self.dir, n))
        except OSError as e:
            self._undo(outgoing, incoming)
            self._write_marker(outgoing)
            raise OSError(f"--out {self.dir}: could not publish the new result ({e}); the previous result is unchanged")
        self._write_marker(incoming)
        self.files, self.published = incoming, True
        shutil.rmtree(old, ignore_errors=True)
        shutil.rmtree(self.staging, ignore_errors=True)

    def close(self):
        """Unless published: removes staging, and what the claim created."""
        if self.fd is None:
            return
        if not self.published:
            shutil.rmtree(self.staging, ignore_errors=True)
            if self.fresh:
                os.unlink(os.path.join(self.dir, MARKER))
                if self.created and not os.listdir(self.dir):
                    os.rmdir(self.dir)
        os.close(self.fd)
        self.fd = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


MAX_MARKER_BYTES = 65536  # include/ftcsim/core/constants.hpp kMaxMarkerBytes


def replace_block(path, block, begin):
    """Writes `block` between `begin` and the END marker after it (atomically, and only if it changed)."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    i = text.find(begin)
    j = text.find(END, i + 1)
    if i < 0 or j < 0:
        sys.exit(f"error: {path}: generated-block markers not found")
    new = text[: i + len(begin)] + "\n" + block + text[j:]
    if new != text:
        write_text(path, new)
