#!/usr/bin/env python3
"""One self-contained HTML page and its Markdown twin from an ftcsim output directory (docs/report.md).

  report.py DIR [--out REPORT_DIR] [--force] [--bin FTCSIM] [--top N]

DIR is a finished `ftcsim sweep --out DIR` (sweep.json, runs.csv[, groups.csv][, cases/]) or an
`ftcsim run --out DIR` (summary.json[, timeseries.csv]). REPORT_DIR (default DIR/report) gets report.html, an
interactive page that embeds plotly.js and needs no network, and report.md with the same content, its figures in
figures/*.svg (matplotlib). REPORT_DIR must be new, empty, or an earlier report's (its marker REPORT_DIR/.ftcsim);
--force also writes beside other files and replaces only report.html, report.md and figures/. Needs python3-plotly
and python3-matplotlib (scripts/install-deps.sh --report); the same inputs give the same bytes.
"""
import argparse
import csv
import hashlib
import html
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
try:
    import charts  # noqa: E402  (plotly and matplotlib)
except ImportError as e:
    sys.exit(f"error: the report draws with python3-plotly and python3-matplotlib ({e}); scripts/install-deps.sh "
             "installs them")
from ftcsim_out import (DELIVERED_DIFFERS_rad_s, MARKER, WHEELS, OutputDir, OutputDirError, case_dir,  # noqa: E402
                        write_text)

# The figure of merit the report sorts and maps by: the pose error, which counts the heading (docs/model.md, "Metrics").
METRIC = "rms_pose_m"
METRIC_TEXT = "RMS pose error"  # in titles: what METRIC is, in words
TIMESERIES_ROWS = 20000  # per-case figures re-run a case with --every so that it writes about this many rows
WORST_BARS = 15
SHORT = {"configuration": "config", "robot.max_wheel_speed": "max_wheel_speed"}  # label names of describing columns
MAX_MAPS = 12  # heat maps drawn at most; more combinations are pooled


class ReportError(Exception):
    pass


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


class Page:
    """Collects sections once and writes them as HTML and as Markdown."""

    def __init__(self, title):
        self.title = title
        self.html, self.md, self.figures, self.charts = [], [f"# {title}\n"], [], []
        self.explorer = None

    def heading(self, text, anchor):
        self.html.append(f"<h2 id='{anchor}'>{html.escape(text)}</h2>")
        self.md.append(f"\n## {md_text(text)}\n")

    def para(self, text):
        self.html.append(f"<p>{html.escape(text)}</p>")
        self.md.append(f"\n{md_text(text)}\n")

    def table(self, header, rows, sortable=False, numeric=()):
        cls = " class='sortable'" if sortable else ""
        h = ["<div class='scroll'><table%s><thead><tr>" % cls]
        for i, c in enumerate(header):
            kind = "num" if i in numeric else "text"
            h.append(f"<th data-kind='{kind}'>{html.escape(c)}</th>")
        h.append("</tr></thead><tbody>")
        for r in rows:
            h.append("<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in r) + "</tr>")
        h.append("</tbody></table></div>")
        self.html.append("".join(h))
        md_cell = lambda v: md_text(str(v)).replace("|", "\\|").replace("\n", " ")
        self.md.append("\n| " + " | ".join(md_cell(c) for c in header) + " |\n|" + "---|" * len(header) + "\n" +
                       "".join("| " + " | ".join(md_cell(v) for v in r) + " |\n" for r in rows))

    def figure(self, name, fig, caption):
        """A chart: drawn by plotly.js in report.html, an SVG file beside report.md. `fig` None: no data."""
        if fig is None:
            self.para(f"{caption}: no data to draw.")
            return
        self.html.append(f"<figure><div class='chart' id='chart-{len(self.charts)}' style='height:{fig.height_px}px'>"
                         f"</div><figcaption>{html.escape(caption)}</figcaption></figure>")
        self.charts.append(fig.chart)
        self.md_figure(name, fig.svg, caption)

    def md_figure(self, name, svg_text, caption):
        self.figures.append((name, svg_text))
        alt = md_text(caption).replace("[", "\\[").replace("]", "\\]")
        self.md.append(f"\n![{alt}](figures/{name}.svg)\n\n{md_text(caption)}\n")

    def html_only(self, text):
        self.html.append(text)

    def write(self, out_dir):
        os.makedirs(os.path.join(out_dir, "figures"), exist_ok=True)
        for name, text in self.figures:
            write_text(os.path.join(out_dir, "figures", name + ".svg"), text)
        write_text(os.path.join(out_dir, "report.md"), "".join(self.md))
        scripts = [f"<script>window.CHARTS = {charts.to_json(self.charts)};</script>"]
        if self.explorer is not None:
            with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "explorer.js"), encoding="utf-8") as f:
                scripts.append(f"<script>window.EXPLORER = {charts.to_json(self.explorer)};</script>\n<script>{f.read()}</script>")
        write_text(os.path.join(out_dir, "report.html"), HTML_HEAD.replace("@TITLE@", html.escape(self.title))
                   .replace("@PLOTLY@", charts.plotly_js()) +
                   f"<h1>{html.escape(self.title)}</h1>\n" + "\n".join(self.html) + "\n" + "\n".join(scripts) + HTML_TAIL)


def md_text(text):
    """Text for Markdown: HTML in labels (<script>, <img onerror>) is shown, never run, as in report.html."""
    return html.escape(text, quote=False)


REPORT_FILES = ["figures", "report.md", "report.html"]  # publish order: report.html, what users open, last


def foreign_in_report(path, name):
    """The first entry at `path` (one of REPORT_FILES) that the report would not have written, or None."""
    if name != "figures":
        return None if os.path.isfile(path) and not os.path.islink(path) else path
    if os.path.islink(path) or not os.path.isdir(path):
        return path
    for e in sorted(os.listdir(path)):
        p = os.path.join(path, e)
        if os.path.islink(p) or not os.path.isfile(p) or not (e.endswith(".svg") or ".svg.tmp." in e):
            return p
    return None


HTML_HEAD = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>@TITLE@</title>
<style>
body { font-family: 'DejaVu Sans', Arial, sans-serif; margin: 24px auto; max-width: 1200px; color: #222; }
table { border-collapse: collapse; font-size: 12px; margin: 8px 0; }
th, td { border: 1px solid #ccc; padding: 3px 6px; text-align: right; white-space: nowrap; }
th { background: #f3f3f3; cursor: pointer; }
td:first-child, th:first-child { text-align: left; }
.scroll { max-height: 520px; overflow: auto; }
figure { margin: 12px 0; }
figcaption { font-size: 12px; color: #555; max-width: 900px; }
.chart { width: 100%; }
.explorer-map { display: inline-block; vertical-align: top; margin: 4px; }
.controls label { margin-right: 14px; font-size: 13px; }
.controls select { font-size: 13px; }
#ex-note { font-size: 12px; color: #555; }
th.asc::after { content: ' \\25B2'; } th.desc::after { content: ' \\25BC'; }
</style>
<script>
window.reportErrors = [];
window.addEventListener('error', function (e) { window.reportErrors.push(String(e.message)); });
</script>
<script>@PLOTLY@</script>
</head><body>
"""

HTML_TAIL = """
<script>
// Sortable tables: click a header; numbers sort as numbers, a blank or '-' last.
document.querySelectorAll('table.sortable').forEach(function (table) {
  var heads = table.querySelectorAll('th');
  heads.forEach(function (th, col) {
    th.addEventListener('click', function () {
      var asc = !th.classList.contains('asc');
      heads.forEach(function (h) { h.classList.remove('asc', 'desc'); });
      th.classList.add(asc ? 'asc' : 'desc');
      var num = th.dataset.kind === 'num';
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      rows.sort(function (a, b) {
        var x = a.cells[col].textContent, y = b.cells[col].textContent;
        if (num) {
          var u = parseFloat(x), v = parseFloat(y);
          if (isNaN(u)) return isNaN(v) ? 0 : 1;
          if (isNaN(v)) return -1;
          return asc ? u - v : v - u;
        }
        return asc ? x.localeCompare(y) : y.localeCompare(x);
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
// The charts, from their JSON (report.py, charts.py); then what a browser test checks: every chart and map drawn
// with a size, every table filled, no script error.
(function () {
  var plots = [];
  try {
    (window.CHARTS || []).forEach(function (c, i) {
      plots.push(Plotly.newPlot('chart-' + i, c.data, c.layout, { displaylogo: false, responsive: true }));
    });
    if (window.explorerReady) plots.push(window.explorerReady());
  } catch (err) {
    window.reportErrors.push(String(err));
  }
  function status() {
    var figs = document.querySelectorAll('.chart, .explorer-map'), drawn = 0;
    figs.forEach(function (d) {
      var s = d.querySelector('.main-svg');
      var b = s ? s.getBoundingClientRect() : { width: 0, height: 0 };
      if (b.width > 0 && b.height > 0 && d.querySelector('.plot')) drawn++;
    });
    var rows = 0;
    document.querySelectorAll('table tbody').forEach(function (t) { rows += t.rows.length; });
    document.body.setAttribute('data-figures', figs.length + '/' + drawn);
    document.body.setAttribute('data-table-rows', String(rows));
    document.body.setAttribute('data-errors', String(window.reportErrors.length));
    document.body.setAttribute('data-rendered', 'yes');
  }
  Promise.all(plots).then(status, function (err) { window.reportErrors.push(String(err)); status(); });
})();
</script>
</body></html>
"""


# --- inputs ---

def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise ReportError(f"{path}: cannot read: {e}")


# The runs.csv columns a sweep report reads besides the descriptive ones (those before `status`); the rest are
# not kept, so that a large sweep's table fits in memory.
RUN_COLUMNS = ("case", "status", "error", "rms_pose_m", "mean_pose_m", "max_abs_pose_m", "steady_state_pose_m",
               "rms_pos_m", "mean_pos_m", "max_abs_pos_m", "steady_state_pos_m", "rms_psi_rad", "twist_shortfall_rms", "fdi_alarms", "fdi_detections", "fdi_missed", "fdi_false_alarms",
               "detection_delay_max_s", "detection_delay_mean_s", "scenario_sha256")


def read_csv(path, keep=None):
    """(header, rows as dicts); keep(column) -> bool chooses the columns kept in the rows (default all)."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            r = csv.reader(f)
            header = next(r)
            idx = [i for i, h in enumerate(header) if keep is None or keep(h)]
            names = [header[i] for i in idx]
            return header, [dict(zip(names, (row[i] for i in idx))) for row in r]
    except (OSError, StopIteration, csv.Error) as e:
        raise ReportError(f"{path}: cannot read: {e}")


def find_ftcsim(given):
    """--bin, else $FTCSIM (scripts/report.sh sets it to the build tree's binary), else ftcsim on the PATH."""
    return given or os.environ.get("FTCSIM") or shutil.which("ftcsim")


def fault_set(row):
    names = row.get("failed_wheel_names", "")
    return names.replace(";", "+") if names else "none"


def case_label(row, extra, short=False):
    parts = [f"case {row['case']}", f"config {row.get('configuration', '?')}", fault_set(row),
             row.get("allocation", "")]
    parts += [row[c] if short else f"{c}={row[c]}" for c in extra if row.get(c, "") != ""]
    return (" · " if short else ", ").join(p for p in parts if p)


FAULT_SET = "failed_wheel_names"  # the describing column behind "fault set" (shown as front_left+rear_right, none)
FAULT_COLUMNS = ("failed_wheels", "failed_wheel_names", "fault_count", "active_pair")  # all say the fault set
SEED = "simulation.seed"


def axis_value(r, c):
    return fault_set(r) if c == FAULT_SET else normalised(r.get(c, ""))


def varies(rows, c):
    """A column varies when it takes two or more values after normalising; a blank (not applicable) is no value."""
    return len({axis_value(r, c) for r in rows} - {""}) > 1


def determined_by(rows, c, axes):
    """Every combination of the axes' values goes with one value of c (c adds nothing to them)."""
    seen = {}
    for r in rows:
        seen.setdefault(tuple(axis_value(r, a) for a in axes), set()).add(axis_value(r, c))
    return bool(axes) and all(len(v) == 1 for v in seen.values())


def choose_layout(header, rows, want_rows=None, want_cols=None, want_facet=None):
    """The heat maps' rows, columns and facets: as asked, else the fault set on rows, the first other varying
    describing column on columns, and the rest as facets; a column the chosen axes already determine is left out."""
    desc = descriptive_columns(header)
    for name, c in (("--rows", want_rows), ("--cols", want_cols)):
        if c is not None and c not in desc:
            raise ReportError(f"{name} {c}: not a column that describes the cases; expected one of " + ", ".join(desc))
    facet_cols = None
    if want_facet is not None:
        facet_cols = [] if want_facet == "none" else [c.strip() for c in want_facet.split(",") if c.strip()]
        for c in facet_cols:
            if c not in desc:
                raise ReportError(f"--facet {c}: not a column that describes the cases; expected one of "
                                  + ", ".join(desc) + ", or none")
    row_axis = want_rows or (FAULT_SET if FAULT_SET in desc else None)
    candidates = [c for c in desc if c != SEED and c not in FAULT_COLUMNS and varies(rows, c)]
    chosen = [c for c in (row_axis,) if c]
    col_axis = want_cols
    given = [c for c in [row_axis, col_axis] + (facet_cols or []) if c]
    if len(set(given)) < len(given):
        raise ReportError("--rows, --cols and --facet name " + ", ".join(given) + ": a column can be on one axis only")
    if col_axis is None:
        col_axis = next((c for c in candidates if c not in chosen and c not in (facet_cols or [])
                         and not determined_by(rows, c, chosen)), None)
    chosen += [col_axis] if col_axis else []
    if facet_cols is None:
        facet_cols = []
        for c in candidates:
            if c not in chosen and not determined_by(rows, c, chosen + facet_cols):
                facet_cols.append(c)
    if row_axis is None:
        raise ReportError("no fault set column to put on the rows; name one with --rows")
    # Beyond MAX_MAPS maps the last facet columns are pooled.
    pooled = []
    while facet_cols and len({tuple(axis_value(r, c) for c in facet_cols) for r in rows}) > MAX_MAPS:
        pooled.insert(0, facet_cols.pop())
    axes = [row_axis] + ([col_axis] if col_axis else []) + facet_cols
    pooled += [c for c in candidates if c not in axes and c not in pooled and not determined_by(rows, c, axes)]
    return {"rows": row_axis, "cols": col_axis, "facets": facet_cols, "pooled": pooled}


def axis_name(c):
    return "fault set" if c == FAULT_SET else c


def sorted_values(rows, c):
    vals = {axis_value(r, c) for r in rows}
    if c == FAULT_SET:
        order = lambda fs: [WHEELS.index(w) if w in WHEELS else len(WHEELS) for w in fs.split("+")]
        return sorted(vals, key=lambda fs: (fs != "none", fs.count("+"), order(fs), fs))
    return sorted(vals, key=lambda v: (number(v) is None, number(v) or 0, v))


def seed_effect(header, ok):
    """What the seed does: the largest spread (max - min) / median of METRIC over the seeds of one configuration, or
    None without a seed axis."""
    if SEED not in header or len({r.get(SEED, "") for r in ok}) < 2:
        return None
    cols = [c for c in descriptive_columns(header) if c != SEED]
    groups = {}
    for r in ok:
        groups.setdefault(tuple(r.get(c, "") for c in cols), []).append(number(r[METRIC]))
    spread = 0.0
    for vals in groups.values():
        med = statistics.median(vals)
        if len(vals) > 1 and med > 0:
            spread = max(spread, (max(vals) - min(vals)) / med)
    return spread


def heatmap_section(page, header, rows, ok, layout):
    R, C, F = layout["rows"], layout["cols"], layout["facets"]
    page.heading(f"{METRIC_TEXT} by {axis_name(R)}" + (f" and {axis_name(C)}" if C else ""), "heatmaps")
    pooled = list(layout["pooled"])
    effect = seed_effect(header, ok)
    seed_text = ""
    if effect is not None:
        pooled.append(SEED)
        seed_text = (" The seed changes nothing here: every seed of a configuration gives the same result."
                     if effect == 0 else
                     f" The seeds are pooled after this check: over the seeds of one configuration {METRIC} varies "
                     f"by up to {charts.fmt(100 * effect, 3)} % of its median.")
    page.para(f"Rows: {axis_name(R)}; columns: {axis_name(C) if C else '(none)'}; one map per "
              + (", ".join(axis_name(c) for c in F) if F else "sweep (no facet)")
              + f" (--rows, --cols, --facet choose them; in report.html, so do the controls above the maps, and the metric too). Each cell is the median of {METRIC} [m] over its ok cases"
              + (f", pooled over {', '.join(pooled)}" if pooled else "")
              + "; ✗n: n cases not ok; grey: no ok case. The colour scale is logarithmic and shared by the maps."
              + seed_text)
    row_vals = sorted_values(rows, R)
    col_vals = sorted_values(rows, C) if C else [""]
    facet_of = lambda r: tuple(axis_value(r, c) for c in F)
    facets = sorted({facet_of(r) for r in rows}, key=lambda t: tuple((number(v) is None, number(v) or 0, v) for v in t))
    title_of = lambda f: ", ".join(f"{axis_name(c)} {v or '(blank)'}" for c, v in zip(F, f)) or "all cases"
    cells = {}
    for r in rows:
        cells.setdefault((facet_of(r), axis_value(r, R), axis_value(r, C) if C else ""), []).append(r)
    vals = [number(r[METRIC]) for r in ok if number(r[METRIC]) > 0]
    lo, hi = (min(vals), max(vals)) if vals else (1e-6, 1.0)
    cname = axis_name(C) if C else ""
    good_of = lambda group: [number(r[METRIC]) for r in group if r["status"] == "ok" and number(r[METRIC]) is not None]
    # report.html: the explorer draws the maps in the page, from these cases, and checks its cells of this layout
    # against `expected` (explorer.js); report.md: the same maps as SVG files.
    expected = {}
    for (f, rv, cv), group in cells.items():
        if good_of(group):
            expected[EXPLORER_SEP.join(f) + EXPLORER_KEY + rv + EXPLORER_KEY + cv] = statistics.median(good_of(group))
    page.explorer = explorer_data(header, rows, layout, expected)
    page.html_only(explorer_controls(page.explorer))
    for i, f in enumerate(facets):
        def cell(rv, cv, f=f):
            group = cells.get((f, rv, cv), [])
            good = good_of(group)
            if not good:
                return None, ""
            bad = len(group) - len(good)
            return statistics.median(good), charts.fmt(statistics.median(good), 2) + (f" ✗{bad}" if bad else "")
        page.md_figure(f"heatmap_{i + 1:02d}",  # by index: labels can be anything
                       charts.heatmap_svg(row_vals, col_vals, cell, f"{METRIC} [m], {title_of(f)}", "m", lo, hi,
                                          cname, axis_name(R)),
                       f"Median {METRIC_TEXT}, {title_of(f)}: rows {axis_name(R)}" + (f", columns {cname}" if C else ""))
    med = lambda g: charts.fmt(statistics.median([number(r[METRIC]) for r in g if r["status"] == "ok"]), 3) \
        if any(r["status"] == "ok" for r in g) else "–"
    page.table(["map", axis_name(R)] + ([f"{cname} {v}" for v in col_vals] if C else [METRIC]),
               [[title_of(f), rv] + [med(cells.get((f, rv, cv), [])) for cv in col_vals] for f in facets for rv in row_vals])


EXPLORER_SEP, EXPLORER_KEY = "\u0001", "\u0002"  # join facet values, and facet, row and column values (explorer.js)
# The metrics the page's explorer offers: (runs.csv column or derived name, text, unit).
EXPLORER_METRICS = [("rms_pose_m", "RMS pose error", "m"), ("rms_pos_m", "RMS position error", "m"),
                    ("rms_psi_rad", "RMS heading error", "rad"),
                    ("peak_commanded_rad_s", "peak commanded wheel speed, known-dead wheels left out", "rad/s"),
                    ("saturated_time_s", "saturated time, summed over the wheels", "s"),
                    ("detection_delay_mean_s", "mean detection delay", "s")]


def metric_values(rows, name):
    """Per case: a runs.csv column's number, or a derived one (the largest peak_qdot_*, the sum of saturated_time_*)."""
    if name == "peak_commanded_rad_s":
        cols = [f"peak_qdot_{w}_rad_s" for w in WHEELS]
        return [max((number(r.get(c)) for c in cols if number(r.get(c)) is not None), default=None) for r in rows]
    if name == "saturated_time_s":
        cols = [f"saturated_time_{w}_s" for w in WHEELS]
        return [sum(number(r.get(c)) for c in cols) if all(number(r.get(c)) is not None for c in cols) else None
                for r in rows]
    return [number(r.get(name)) for r in rows]


def explorer_data(header, rows, layout, expected):
    """What explorer.js needs: each axis column's sorted values and each case's index into them, the metrics per
    case, which cases are ok, the default layout and report.py's medians for it."""
    desc = descriptive_columns(header)
    axes = [layout["rows"]] + ([layout["cols"]] if layout["cols"] else []) + layout["facets"]
    names = [c for c in desc if c in axes or (c != SEED and (c == FAULT_SET or c not in FAULT_COLUMNS) and varies(rows, c))]
    columns = []
    for c in names:
        vals = sorted_values(rows, c)
        at = {v: i for i, v in enumerate(vals)}
        columns.append({"name": c, "title": axis_name(c), "values": vals, "index": [at[axis_value(r, c)] for r in rows]})
    metrics = []
    for name, text, unit in EXPLORER_METRICS:
        vals = metric_values(rows, name)
        if name == METRIC or any(v is not None for v in vals):
            metrics.append({"name": name, "title": text, "unit": unit,
                            "values": [v if v is not None and math.isfinite(v) else None for v in vals]})
    return {"columns": columns, "metrics": metrics, "ok": [1 if r["status"] == "ok" else 0 for r in rows],
            "defaults": {"metric": METRIC, "rows": layout["rows"], "cols": layout["cols"] or "", "facets": layout["facets"]},
            "expected": expected, "max_maps": MAX_MAPS}


def explorer_controls(ex):
    """The explorer's selects, set to the default layout, and the box its maps are drawn into."""
    d = ex["defaults"]

    def select(ident, text, options, chosen):
        opts = "".join(f"<option value='{html.escape(v)}'{' selected' if v == chosen else ''}>{html.escape(t)}</option>"
                       for v, t in options)
        return f"<label>{html.escape(text)} <select id='{ident}'>{opts}</select></label>"
    cols = [(c["name"], c["title"]) for c in ex["columns"]]
    facet_opts = [("", "none (one map)")] + cols
    if len(d["facets"]) > 1:
        facet_opts.insert(1, (",".join(d["facets"]), " and ".join(axis_name(c) for c in d["facets"])))
    return ("<div class='controls'>"
            + select("ex-metric", "metric", [(m["name"], f"{m['name']}: {m['title']} [{m['unit']}]") for m in ex["metrics"]], d["metric"])
            + select("ex-rows", "rows", cols, d["rows"])
            + select("ex-cols", "columns", [("", "none")] + cols, d["cols"])
            + select("ex-facet", "one map per", facet_opts, ",".join(d["facets"]))
            + "</div><p id='ex-note'></p><div id='ex-maps'></div>")


def worst_groups(header, ok):
    """The WORST_BARS configurations with the largest median METRIC: the ok cases grouped by every describing column
    but the seed, so that one configuration's seeds take one row."""
    cols = [c for c in descriptive_columns(header) if c != "simulation.seed"]
    groups = {}
    for r in ok:
        groups.setdefault(tuple(r.get(c, "") for c in cols), []).append(r)
    ranked = sorted(groups.values(), key=lambda g: (-statistics.median(number(r[METRIC]) for r in g), int(g[0]["case"])))
    return ranked[:WORST_BARS]


def normalised(v):
    """A list of equal values ("0;0", one per failed wheel) is that one value."""
    parts = v.split(";")
    return parts[0] if len(set(parts)) == 1 else v


def group_label(header, ok, g):
    """The values that vary over the ok cases first (the fault set leading), then the seed range and the cases. A
    column varies when it takes two or more values after normalising; a blank (not applicable) is not a value."""
    cols = [c for c in descriptive_columns(header)
            if c not in ("simulation.seed", "failed_wheels", "fault_count", "active_pair")
            and len({normalised(r.get(c, "")) for r in ok} - {""}) > 1]
    first = g[0]
    parts = [fault_set(first) if c == "failed_wheel_names" else f"{SHORT.get(c, c.rsplit('.', 1)[-1])} {normalised(first.get(c, ''))}"
             for c in sorted(cols, key=lambda c: c != "failed_wheel_names")]
    if "failed_wheel_names" not in cols and "failed_wheel_names" in header:
        parts.insert(0, fault_set(first))
    vals = [number(r[METRIC]) for r in g]
    if len(g) > 1:
        parts.append(f"{len(g)} seeds, {charts.fmt(min(vals), 3)}..{charts.fmt(max(vals), 3)} m")
    parts.append(f"case {first['case']}" + (f"+{len(g) - 1}" if len(g) > 1 else ""))
    return " · ".join(p for p in parts if p)


def descriptive_columns(header):
    """The columns that say what a case is: those before `status`."""
    return header[1:header.index("status")] if "status" in header else header[1:]


# --- per-case figures ---

def timeseries_of(sweep_dir, manifest, row, ftcsim, tmp):
    """A case's timeseries.csv: written by --per-run --timeseries, or run again from its resolved scenario, which
    is cases/NNNNNN/scenario.resolved.yaml (--per-run) or what `ftcsim sweep --print-case` prints for it."""
    d = case_dir(sweep_dir, row["case"])
    ts = os.path.join(d, "timeseries.csv")
    scen = os.path.join(d, "scenario.resolved.yaml")
    # A case directory is this row's only if its resolved scenario has the row's hash (docs/report.md).
    own = os.path.exists(scen) and file_sha256(scen) == row.get("scenario_sha256")
    if own and os.path.exists(ts):
        return ts, None
    if not ftcsim:
        return None, "ftcsim not found (give --bin)"
    if not own:
        sw = manifest.get("sweep", {})
        if not os.path.exists(sw.get("file", "")):
            return None, (f"no case directory of this row (cases/{int(row['case']):06d} is missing, or its scenario "
                          f"hash is not the row's), and the sweep file {sw.get('file', '?')} is not found from here: "
                          "run the report where the sweep was run, or the sweep with --per-run")
        cmd = [ftcsim, "sweep", sw["file"], "--print-case", str(row["case"])]
        for s in sw.get("sets", []):
            cmd += ["--set", s]
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        if r.returncode != 0:
            return None, f"ftcsim sweep --print-case failed: {r.stderr.decode(errors='replace').strip()}"
        if hashlib.sha256(r.stdout).hexdigest() != row.get("scenario_sha256"):
            return None, (f"{sw['file']} has changed since the sweep ran: its case {row['case']} no longer has the "
                          "scenario hash in runs.csv")
        scen = os.path.join(tmp, f"case_{int(row['case']):06d}.yaml")
        with open(scen, "wb") as f:
            f.write(r.stdout)
    with open(scen, encoding="utf-8") as f:
        m = re.search(r"# \[s\], (\d+) steps", f.read())
    every = max(1, int(m.group(1)) // TIMESERIES_ROWS) if m else 1
    out = os.path.join(tmp, f"run_{int(row['case']):06d}")
    r = subprocess.run([ftcsim, "run", scen, "-q", "--timeseries", "--every", str(every), "--out", out],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        return None, f"re-running the case failed: {r.stderr.strip()}"
    return os.path.join(out, "timeseries.csv"), None


def file_sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def load_series(path):
    with open(path, newline="") as f:
        rd = csv.reader(f)
        header = next(rd)
        cols = {h: [] for h in header}
        for row in rd:
            for h, v in zip(header, row):
                cols[h].append(float(v) if v not in ("", "nan") else float("nan"))
    return cols


def case_figures(page, name, ts_path, title):
    c = load_series(ts_path)
    t = c["t_s"]
    onsets = []
    for w, wheel in enumerate(WHEELS):
        h = c[f"health_{w + 1}_{wheel}"]
        for k in range(1, len(h)):
            if h[k] != h[k - 1]:
                onsets.append((t[k], f"{wheel} {charts.fmt(h[k], 2)}"))
    page.figure(f"{name}_path", charts.lines(
        [(c["x_d_m"], c["y_d_m"], "reference", "#555", "dash"), (c["x_m"], c["y_m"], "robot", charts.COLORS[0], None)],
        "x [m]", "y [m]", f"{title}: path", equal=True), f"{title}: the reference and the robot's path")
    page.figure(f"{name}_error", charts.lines(
        [(t, c["e_pos_m"], "position error [m]", charts.COLORS[1], None),
         (t, [abs(v) for v in c["e_psi_rad"]], "|heading error| [rad]", charts.COLORS[2], None)],
        "t [s]", "error", f"{title}: errors", vlines=onsets), f"{title}: position and heading error; dash-dotted lines mark health changes, named in the legend")
    series, differ = [], False
    for w, wheel in enumerate(WHEELS):
        q, om = c[f"qdot_{w + 1}_{wheel}_rad_s"], c[f"omega_{w + 1}_{wheel}_rad_s"]
        if any(abs(a - b) > DELIVERED_DIFFERS_rad_s for a, b in zip(q, om)):
            differ = True
            series.append((t, q, f"{wheel} commanded", charts.COLORS[w], "dash"))
            series.append((t, om, f"{wheel} delivered", charts.COLORS[w], None))
        else:
            series.append((t, q, f"{wheel} commanded = delivered", charts.COLORS[w], None))
    page.figure(f"{name}_wheels", charts.lines(series, "t [s]", "wheel speed [rad/s]", f"{title}: wheel speeds",
                                               vlines=onsets),
                f"{title}: " + ("commanded (dashed) and delivered wheel speeds, where they differ" if differ else
                                "wheel speeds (every wheel delivers what it is commanded)"))
    series = [(t, c[f"health_known_{w + 1}_{wheel}"], f"{wheel} known", charts.COLORS[w], None) for w, wheel in enumerate(WHEELS)]
    series += [(t, [0.02 * w + v * 0.5 for v in c[f"saturated_{w + 1}_{wheel}"]], f"{wheel} saturated (0/0.5)", charts.COLORS[w], "dot")
               for w, wheel in enumerate(WHEELS) if any(c[f"saturated_{w + 1}_{wheel}"])]
    series.append((t, [0.5 * v for v in c["line_of_sight"]], "line of sight on (0.5)", "#000", "dash"))
    page.figure(f"{name}_health", charts.lines(series, "t [s]", "[-]", f"{title}: known health, saturation, guidance"),
                f"{title}: the health the controller knows, saturation flags and the LOS flag (offset to stay visible)")
    page.figure(f"{name}_xi_c", charts.lines(
        [(t, c["xi_c_u_m_s"], "u [m/s]", charts.COLORS[0], None), (t, c["xi_c_v_m_s"], "v [m/s]", charts.COLORS[1], None),
         (t, c["xi_c_r_rad_s"], "r [rad/s]", charts.COLORS[2], None)], "t [s]", "xi_c", f"{title}: twist command xi_c"),
        f"{title}: the twist command of eq. (12)")
    if f"torque_1_{WHEELS[0]}_Nm" in c:  # the dynamic plant (docs/dynamics.md, "Outputs")
        tk, nk = t[:-1], len(t) - 1  # the torque from t_k has no value at the last sample
        page.figure(f"{name}_torque", charts.lines(
            [(tk, c[f"torque_{w + 1}_{wheel}_Nm"][:nk], wheel, charts.COLORS[w], None) for w, wheel in enumerate(WHEELS)],
            "t [s]", "torque [N m]", f"{title}: delivered motor torque", vlines=onsets),
            f"{title}: the torque each motor delivers at the wheel (dynamic plant)")
        page.figure(f"{name}_slip", charts.lines(
            [(t, c[f"slip_{w + 1}_{wheel}_m_s"], wheel, charts.COLORS[w], None) for w, wheel in enumerate(WHEELS)],
            "t [s]", "slip [m/s]", f"{title}: slip across the rollers", vlines=onsets),
            f"{title}: slip across the rollers, sigma_i = n_i . v_ci - a cos(gamma_i) omega_i (dynamic plant)")


# --- sweep ---

def parse_baseline(text):
    """--baseline COLUMN=VALUE[,COLUMN=VALUE...], e.g. allocation=pinv or allocation=pinv,desaturation=none."""
    conds = []
    for part in (text or "").split(","):
        col, sep, val = part.partition("=")
        if not sep or not col.strip() or not val.strip():
            raise ReportError(f"--baseline {text}: expected COLUMN=VALUE[,COLUMN=VALUE...], e.g. allocation=pinv")
        conds.append((col.strip(), val.strip()))
    return conds


def baseline_section(page, header, rows, baseline):
    """Per fault set, each other value of the baseline's first column against the baseline cases: the median over
    pairs of cases that agree in every other describing column of METRIC / METRIC(baseline), and the pairs won and
    lost."""
    desc = descriptive_columns(header)
    for c, v in baseline:
        if c not in desc:
            raise ReportError(f"--baseline {c}={v}: {c} is not a column that describes the cases; expected one of "
                              + ", ".join(desc))
        present = sorted({r.get(c, "") for r in rows})
        if v not in present:
            raise ReportError(f"--baseline {c}={v}: no case has {c} {v}; its values are " + ", ".join(present))
    col, val = baseline[0]
    named = {c for c, _ in baseline}
    label = ", ".join(f"{c} {v}" for c, v in baseline)
    is_base = lambda r: all(r.get(c, "") == v for c, v in baseline)
    # A column whose every value goes with one value of the compared column (a grid axis that sets it, such as a
    # controller mapping that names the allocation) cannot be equal across a pair: it is left out of the pairing.
    with_col = {}
    for r in rows:
        for c in desc:
            with_col.setdefault(c, {}).setdefault(r.get(c, ""), set()).add(r.get(col, ""))
    tied = [c for c in desc if c not in named and all(len(vs) == 1 for vs in with_col[c].values())]
    others = [c for c in desc if c not in named and c not in tied]
    key = lambda r: tuple(r.get(c, "") for c in others)
    base = {}
    for r in rows:
        if is_base(r):
            base.setdefault(key(r), r)

    def partner(r):
        """The baseline case with r's key; a column r leaves blank (not applicable to it, such as desaturation for
        wls) matches any value, if that leaves exactly one candidate."""
        if key(r) in base:
            return base[key(r)]
        k = key(r)
        if "" not in k:
            return None
        cands = [b for bk, b in base.items() if all(x == "" or x == y for x, y in zip(k, bk))]
        return cands[0] if len(cands) == 1 else None
    values = sorted({r.get(col, "") for r in rows} - {val})
    pairs = {}  # (fault set, value) -> ratios
    members = {}  # (fault set, value) -> the cases paired
    unpaired = []
    for r in rows:
        v = r.get(col, "")
        if v == val:
            continue
        b = partner(r)
        m, mb = number(r.get(METRIC)), None if b is None else number(b.get(METRIC))
        if b is None or r["status"] != "ok" or b["status"] != "ok" or m is None or not mb:
            unpaired.append(r)
            continue
        pairs.setdefault((fault_set(r), v), []).append(m / mb)
        members.setdefault((fault_set(r), v), []).append(r)
    sets = sorted_values(rows, FAULT_SET)
    page.heading(f"Against {label}", "baseline")
    # Pooled: the columns that differ between the cases of one cell.
    varying = [c for c in others + [c for c, _ in baseline[1:]]
               if any(len({r.get(c, "") for r in rs}) > 1 for rs in members.values())]
    # The columns that keep unpaired cases from every baseline case: a value no baseline case has.
    base_vals = {c: {r.get(c, "") for r in rows if is_base(r)} for c in others}
    blocking = sorted({c for r in unpaired for c in others if r.get(c, "") not in base_vals[c]})
    page.para(f"{METRIC} of each {col} divided by that of {label} on the same case (every other describing column "
              f"equal), per fault set: the median ratio over the pairs, then the pairs won (ratio < 1, better than "
              f"the baseline) and lost (> 1). " + (f"Pooled over {', '.join(varying)}. " if varying else "")
              + (f"Not compared, since each of their values goes with one {col}: {', '.join(tied)}. " if tied else "")
              + (f"{len(unpaired)} case(s) without an ok partner, or with a partner at 0, are left out" if unpaired else "")
              + (f"; the baseline has none of their values of {', '.join(blocking)}: name the value to compare with "
                 f"in --baseline (e.g. --baseline {col}={val},{blocking[0]}=VALUE)." if blocking else "."
                 if unpaired else ""))

    def cell(fs, v):
        rs = pairs.get((fs, v), [])
        if not rs:
            return "–"
        med = statistics.median(rs)
        won, lost = sum(x < 1 for x in rs), sum(x > 1 for x in rs)
        mark = "better" if med < 1 else "worse" if med > 1 else "equal"
        return f"{charts.fmt(med, 3)} {mark} (won {won}, lost {lost} of {len(rs)})"
    page.table(["fault set"] + [f"{col} {v}" for v in values], [[fs] + [cell(fs, v) for v in values] for fs in sets])


def sweep_report(d, out, ftcsim, top, baseline=None, axes=(None, None, None)):
    manifest = read_json(os.path.join(d, "sweep.json"))
    columns = manifest.get("columns", [])
    described = set(columns[1:columns.index("status")]) if "status" in columns else None
    header, rows = read_csv(os.path.join(d, "runs.csv"),
                            None if described is None else
                            lambda c: c in described or c in RUN_COLUMNS or c.startswith(("saturated_time_", "peak_qdot_")))
    sw = manifest.get("sweep", {})
    page = Page(f"ftcsim sweep report: {sw.get('name', os.path.basename(d))}")
    global METRIC, METRIC_TEXT
    if METRIC not in header and "rms_pos_m" in header:  # a sweep written before the pose error existed
        METRIC, METRIC_TEXT = "rms_pos_m", "RMS position error"
        page.para("This sweep's runs.csv has no rms_pose_m (an earlier ftcsim wrote it): the report ranks and maps by "
                  "rms_pos_m, which does not count the heading.")
    page.heading("Manifest", "manifest")
    fc = manifest.get("ftcsim", {})
    shard = manifest.get("shard", {})
    page.table(["item", "value"], [
        ["ftcsim version", fc.get("version", "")], ["ftcsim commit", fc.get("commit", "")],
        ["sweep", sw.get("name", "")], ["sweep file", sw.get("file", "")], ["sweep sha256", sw.get("sha256", "")],
        ["base file", sw.get("base_file", "")], ["base sha256", sw.get("base_sha256", "")],
        ["--set", " ".join(sw.get("sets", [])) or "(none)"], ["cases", sw.get("cases_total", len(rows))],
        ["shard", f"{shard.get('index', 1)}/{shard.get('count', 1)}"], ["directory", d]])

    status = {}
    for r in rows:
        status[r["status"]] = status.get(r["status"], 0) + 1
    ok = [r for r in rows if r["status"] == "ok" and number(r.get(METRIC)) is not None]
    page.para("Cases by status: " + ", ".join(f"{k} {v}" for k, v in sorted(status.items())) + ".")
    layout = choose_layout(header, rows, *axes)
    desc = descriptive_columns(header)
    fixed = {"configuration", "fault_count", "failed_wheels", "failed_wheel_names", "active_pair", "health",
             "onset_s", "allocation", "desaturation"}
    extra = [c for c in desc if c not in fixed and len({r.get(c, "") for r in rows}) > 1]

    # Heat maps: rows x columns, one map per facet; a cell is the median over its cases (docs/report.md, "Layout").
    if ok:
        heatmap_section(page, header, rows, ok, layout)

        page.heading("Worst cases", "worst")
        groups = worst_groups(header, ok)
        seeded = any(len(g) > 1 for g in groups)
        labels = [group_label(header, ok, g) for g in groups]
        page.figure("worst_cases", charts.bars(labels, [statistics.median(number(r[METRIC]) for r in g) for g in groups],
                                            f"The {len(groups)} largest {METRIC_TEXT}s" + (", median over the seeds" if seeded else ""),
                                            f"{METRIC} [m]"),
                    f"The {len(groups)} " + ("configurations (cases that differ only in the seed are one row, with the "
                                             "median and the range over the seeds)" if seeded else "ok cases")
                    + f" with the largest {METRIC}; each label leads with the values that vary")

    # The case table: the worst `top` cases by the metric, then any case that is not ok.
    if baseline:
        baseline_section(page, header, rows, baseline)

    page.heading("Cases", "cases")
    ranked = sorted(ok, key=lambda r: (-number(r[METRIC]), int(r["case"])))
    shown = ranked[:top] + [r for r in rows if r["status"] != "ok" or number(r.get(METRIC)) is None][:top]
    page.para(f"{len(shown)} of {len(rows)} cases: the {min(top, len(ranked))} with the largest {METRIC} and up to {top} "
              "that are not ok. Click a header to sort. Every case is in runs.csv.")
    cols = ["case"] + [c for c in ("configuration", "failed_wheel_names", "health", "onset_s", "allocation") if c in header]
    cols += extra + ["status", "rms_pose_m", "rms_pos_m", "mean_pos_m", "max_abs_pos_m", "steady_state_pos_m", "rms_psi_rad"]
    sat_cols = [c for c in header if c.startswith("saturated_time_")]
    has_sat = any(number(r.get(c)) for r in rows for c in sat_cols)
    has_fdi = "fdi_detections" in header and any(r.get("fdi_detections", "") != "" for r in rows)
    if has_sat:
        cols += ["saturated_time_s (sum)", "twist_shortfall_rms"]
    if has_fdi:
        cols += ["fdi_detections", "fdi_false_alarms", "detection_delay_max_s"]
    numeric_cols = {i for i, c in enumerate(cols) if c not in ("failed_wheel_names", "allocation", "status", "health", "onset_s") and c not in extra}

    def value(r, c):
        if c == "saturated_time_s (sum)":
            return charts.fmt(sum(number(r.get(s)) or 0 for s in sat_cols), 4)
        v = r.get(c, "")
        n = number(v)
        return charts.fmt(n, 4) if n is not None and c not in ("case", "configuration") and not c.startswith("fdi_") else v
    page.table(cols, [[value(r, c) for c in cols] for r in shown], sortable=True, numeric=numeric_cols)

    if has_sat:
        page.heading("Saturation", "saturation")
        lines = []
        for a in sorted({r.get("allocation", "") for r in rows}):
            group = [r for r in rows if r.get("allocation") == a and r["status"] == "ok"]
            if not group:
                continue
            sat = [sum(number(r.get(s)) or 0 for s in sat_cols) for r in group]
            short = [number(r.get("twist_shortfall_rms")) or 0 for r in group]
            lines.append([a, len(group), sum(1 for v in sat if v > 0), charts.fmt(statistics.mean(sat), 4),
                          charts.fmt(max(sat), 4), charts.fmt(statistics.mean(short), 4)])
        page.table(["allocation", "ok cases", "cases with saturation", "mean saturated time [s] (all wheels)",
                    "max saturated time [s]", "mean twist shortfall rms"], lines)
    if has_fdi:
        page.heading("Fault detection", "detection")
        key = "controller.health" if "controller.health" in header else None
        lines = []
        for k in sorted({r.get(key, "") for r in rows}) if key else [""]:
            group = [r for r in rows if (not key or r.get(key) == k) and r["status"] == "ok"]
            delays = [number(r.get("detection_delay_mean_s")) for r in group if number(r.get("detection_delay_mean_s")) is not None]
            lines.append([k or "all", len(group), sum(int(number(r.get("fdi_detections")) or 0) for r in group),
                          sum(int(number(r.get("fdi_missed")) or 0) for r in group),
                          sum(int(number(r.get("fdi_false_alarms")) or 0) for r in group),
                          charts.fmt(statistics.mean(delays), 4) if delays else "–",
                          charts.fmt(max(delays), 4) if delays else "–"])
        page.table([key or "cases", "ok cases", "detections", "missed", "false alarms", "mean detection delay [s]",
                    "max of the mean delays [s]"], lines)

    groups_path = os.path.join(d, "groups.csv")
    if os.path.exists(groups_path):
        gh, groups = read_csv(groups_path)
        page.heading("Monte Carlo bands", "bands")
        keys = gh[1:gh.index("runs")] if "runs" in gh else []
        varying = [k for k in keys if len({g.get(k, "") for g in groups}) > 1
                   and (k == FAULT_SET or k not in FAULT_COLUMNS or FAULT_SET not in keys)] or keys[:1]
        label = lambda g: f"group {g.get('group', '')}: " + ", ".join(
            f"{k}={g[k]}" for k in varying if g.get(k, "") != "")
        stats = [{s: number(g.get(f"{METRIC}_{s}")) for s in ("mean", "sd", "p5", "p50", "p95")} for g in groups]
        page.figure("monte_carlo_bands", charts.bands([label(g) for g in groups], stats, f"{METRIC} over the seeds of each group",
                                                   f"{METRIC} [m]"),
                    "Each group of cases that differ only in the seed (groups.csv)")
        page.table(["group", "runs", "ok"] + [f"{METRIC}_{s}" for s in ("mean", "sd", "p5", "p50", "p95")],
                   [[label(g), g.get("runs", ""), g.get("ok", "")] + [charts.fmt(number(g.get(f"{METRIC}_{s}")), 4)
                                                                      for s in ("mean", "sd", "p5", "p50", "p95")]
                    for g in groups])

    if ok:
        page.heading("Worst and best case", "per-case")
        worst, best = ranked[0], ranked[-1]
        with tempfile.TemporaryDirectory() as tmp:
            for tag, r in (("worst", worst), ("best", best)):
                ts, why = timeseries_of(d, manifest, r, ftcsim, tmp)
                title = f"{tag} case {r['case']}"
                page.para(f"The {tag} case: {case_label(r, extra)}; {METRIC} {charts.fmt(number(r[METRIC]), 4)} m.")
                if ts:
                    case_figures(page, f"{tag}_case", ts, title)
                else:
                    page.para(f"No figures for the {tag} case: {why}.")
    return page


# --- run ---

def run_report(d, out):
    s = read_json(os.path.join(d, "summary.json"))
    sc = s.get("scenario", {})
    page = Page(f"ftcsim run report: {sc.get('name') or os.path.basename(os.path.normpath(d))}")
    page.heading("Manifest", "manifest")
    fc = s.get("ftcsim", {})
    page.table(["item", "value"], [["ftcsim version", fc.get("version", "")], ["ftcsim commit", fc.get("commit", "")],
                                   ["scenario", sc.get("name", "")], ["scenario file", sc.get("file", "")],
                                   ["scenario sha256", sc.get("sha256", "")], ["status", s.get("status", "")],
                                   ["steps", s.get("steps", "")], ["dt [s]", s.get("dt_s", "")],
                                   ["duration [s]", s.get("duration_s", "")], ["directory", d]])
    m = s.get("metrics", {})
    page.heading("Tracking errors", "errors")
    units = {"x": "m", "y": "m", "psi": "rad", "pos": "m"}
    page.table(["statistic"] + [f"{c} [{u}]" for c, u in units.items()],
               [[k] + [charts.fmt(m[k].get(c), 6) for c in units] for k in m if isinstance(m[k], dict)])
    if s.get("warnings"):
        page.para("Warnings: " + "; ".join(map(str, s["warnings"])))
    dp = s.get("dynamic_plant")
    if isinstance(dp, dict):
        page.heading("Dynamic plant", "dynamic_plant")
        wh = dp.get("wheels", {})
        keys = [("slip_rms_m_s", "RMS slip [m/s]"), ("slipping_time_s", "slipping [s]"), ("peak_torque_Nm", "peak torque [N m]"),
                ("torque_limited_time_s", "at the torque limit [s]"), ("energy_J", "energy [J]")]
        page.table(["wheel"] + [label for _, label in keys],
                   [[w] + [charts.fmt(wh.get(w, {}).get(k), 4) for k, _ in keys] for w in WHEELS])
        page.para(f"Motor period {charts.fmt(dp.get('motor_period_s'), 4)} s; energy used {charts.fmt(dp.get('energy_J'), 4)} J; "
                  f"Newton iterations per plant step {charts.fmt(dp.get('newton_mean_iterations'), 4)}; unconverged plant "
                  f"steps {dp.get('unconverged_steps')}.")
    ts = os.path.join(d, "timeseries.csv")
    listed = marker_files(d)
    if os.path.exists(ts) and listed is not None and "timeseries.csv" not in listed:
        page.para(f"{ts} is not drawn: {os.path.join(d, MARKER)} does not list it, so it is not this run's.")
    elif os.path.exists(ts):
        page.heading("Time series", "timeseries")
        case_figures(page, "run", ts, "run")
    else:
        page.para("No timeseries.csv: run with --timeseries (and --every N for long runs) for the figures.")
    return page


def marker_files(d):
    """The files DIR/.ftcsim lists as ftcsim's, or None for a directory without a marker (an older ftcsim)."""
    try:
        with open(os.path.join(d, MARKER), encoding="utf-8") as f:
            files = json.load(f).get("files")
        return files if isinstance(files, list) else []
    except FileNotFoundError:
        return None
    except (OSError, ValueError, AttributeError):
        return []


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("dir", help="an ftcsim sweep or run output directory")
    ap.add_argument("--out", help="report directory (default DIR/report): new, empty, or an earlier report's")
    ap.add_argument("--force", action="store_true",
                    help="also write into a non-empty REPORT_DIR without ftcsim's marker; replaces only "
                         "report.html, report.md and figures/")
    ap.add_argument("--bin", help="the ftcsim binary, to re-run the worst and best cases (default $FTCSIM, else ftcsim on the PATH)")
    ap.add_argument("--top", type=int, default=200, help="cases in the table (default 200)")
    ap.add_argument("--rows", metavar="COLUMN", help="the heat maps' rows (default the fault set, failed_wheel_names)")
    ap.add_argument("--cols", metavar="COLUMN", help="their columns (default the first other describing column that varies)")
    ap.add_argument("--facet", metavar="COLUMN[,COLUMN...]",
                    help="one map per combination of these (default the other varying columns; none: one map)")
    ap.add_argument("--baseline", metavar="COLUMN=VALUE",
                    help="a sweep's ratio table against the cases with these values, e.g. allocation=pinv or "
                         "allocation=pinv,desaturation=none; the first column is the one compared")
    a = ap.parse_args()
    d = a.dir.rstrip("/") or "/"
    out = a.out or os.path.join(d, "report")
    try:
        if os.path.exists(os.path.join(d, "sweep.json")):
            baseline = parse_baseline(a.baseline) if a.baseline is not None else None
            make = lambda: sweep_report(d, out, find_ftcsim(a.bin), a.top, baseline, (a.rows, a.cols, a.facet))
        elif os.path.exists(os.path.join(d, ".sweep-partial")) or os.path.exists(os.path.join(d, "runs.csv")):
            raise ReportError(f"{d}: the sweep has not finished (no sweep.json); finish it with ftcsim sweep --resume")
        elif os.path.exists(os.path.join(d, "summary.json")):
            for opt, v in (("--baseline", a.baseline), ("--rows", a.rows), ("--cols", a.cols), ("--facet", a.facet)):
                if v is not None:
                    raise ReportError(f"{opt} {v}: applies to a sweep's report; {d} is one run")
            make = lambda: run_report(d, out)
        else:
            raise ReportError(f"{d}: not an ftcsim output directory (expected sweep.json or summary.json)")
        with OutputDir(out, "report", REPORT_FILES, foreign_in_report, force=a.force) as od:
            page = make()
            for n in od.adopted:
                print(f"warning: --force: replaced {os.path.join(out, n)}, which ftcsim had not written", file=sys.stderr)
            page.write(od.fresh_staging())
            od.publish(REPORT_FILES)
    except (ReportError, OutputDirError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {os.path.join(out, 'report.html')} and report.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
