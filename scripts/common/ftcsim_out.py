"""What the scripts that read ftcsim's outputs share: the names (wheel order of eq. 2, the wheel pairs of the
two-fault study, the case directories of `ftcsim sweep --per-run`), reading runs.csv / runs.jsonl / summaries,
the number formats of the generated tables, atomic writes, and the generated blocks of README.md and docs/.
Tested by tests/python/test_ftcsim_out.py."""
import csv
import json
import math
import os
import sys

WHEELS = ["front_left", "rear_left", "rear_right", "front_right"]  # wheel numbers 1..4
PAIRS = ["front", "rear", "left", "right", "primary_diagonal", "secondary_diagonal"]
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
def write_text(path, text):
    """Writes `text` to path atomically (a temporary file beside it, then a rename)."""
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def write_csv(path, rows, header=None):
    """Writes the lists `rows` (after `header`, if given) as CSV with \\n line ends, atomically."""
    with open(path + ".tmp", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        if header is not None:
            w.writerow(header)
        w.writerows(rows)
    os.replace(path + ".tmp", path)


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
