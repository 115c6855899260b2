"""The report's figures. Each is described once and drawn twice: as a plotly.js chart inside report.html (hover
for values, drag to zoom, double-click to reset, click a legend entry to hide its line) and as an SVG file by
matplotlib for report.md. Both libraries are Debian packages (python3-plotly, python3-matplotlib).

The same data give the same bytes: the charts' JSON is written with sorted keys and numbers rounded to
SIGNIFICANT digits, and matplotlib's SVG carries no date and a fixed hash salt. Long series are decimated per
pixel column (decimate()): each column keeps its first, last, lowest and highest point, so the drawn line differs
from the full one by less than one pixel (PIXEL_TOLERANCE) at the chart's full width.
"""
import html
import io
import json
import math

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402
import plotly.graph_objects as go  # noqa: E402
from plotly.offline import get_plotlyjs  # noqa: E402

PIXEL_TOLERANCE = 1.0  # [px] the largest distance between the decimated and the full line
PLOT_WIDTH_PX = 1100  # [px] the widest plot area a chart gets in report.html; decimation is for this width
SIGNIFICANT = 7  # digits of every number in a chart's JSON: below a pixel at any zoom a page can show
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
ONSET_COLOR = "#777"
DASH = {None: "solid", "dash": "dash", "dot": "dot"}  # plotly's names; matplotlib's below
MPL_DASH = {None: "-", "dash": "--", "dot": ":"}
LAYOUT = dict(template="plotly_white", margin=dict(l=70, r=20, t=50, b=50), hovermode="closest",
              font=dict(family="DejaVu Sans, Arial, sans-serif", size=12),
              legend=dict(x=1.02, xanchor="left", y=1, yanchor="top"))  # legends right of the plot, off the data

matplotlib.rcParams.update({"svg.hashsalt": "ftcsim-report", "svg.fonttype": "none", "font.size": 9,
                            "font.family": "DejaVu Sans", "axes.grid": True, "grid.color": "#ddd"})


def plotly_js():
    """plotly.js as python3-plotly ships it (one file, no network)."""
    return get_plotlyjs()


def fmt(v, digits=3):
    """A number for labels: `digits` significant digits, %g style."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return f"{v:.{digits}g}"


def label(text):
    """Text for plotly, which reads a small set of HTML tags in labels: escaped, so that < and & show as written."""
    return html.escape(str(text), quote=False)


def mpl_text(text):
    """Text for matplotlib, which reads $...$ as mathematics: a dollar sign shows as written."""
    return str(text).replace("$", r"\$")


def rounded(v):
    if isinstance(v, float):
        return float(f"{v:.{SIGNIFICANT}g}") if math.isfinite(v) else None
    if isinstance(v, (list, tuple)):
        return [rounded(x) for x in v]
    if isinstance(v, dict):
        return {k: rounded(x) for k, x in v.items()}
    return v


def to_json(obj):
    """JSON for inside a <script>: sorted keys, and '<' written as \\u003c so that no label can close the script."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False).replace("<", "\\u003c")


def decimate(xs, ys, x0, x1, width_px=PLOT_WIDTH_PX):
    """Indices to draw: per pixel column, the first, last, min and max point (in x order)."""
    n = len(xs)
    if n <= 4 * width_px:
        return list(range(n))
    keep = []
    col_of = lambda x: int((x - x0) / (x1 - x0) * width_px) if x1 > x0 else 0
    i = 0
    while i < n:
        c = col_of(xs[i])
        j = i
        lo = hi = i
        while j + 1 < n and col_of(xs[j + 1]) == c:
            j += 1
            if ys[j] < ys[lo]:
                lo = j
            if ys[j] > ys[hi]:
                hi = j
        keep.extend(sorted({i, lo, hi, j}))
        i = j + 1
    return keep


class Figure:
    """One figure: the plotly chart (data and layout, checked by plotly's own validators) and the SVG text."""

    def __init__(self, traces, layout, draw, size_in, height_px):
        spec = go.Figure(data=traces, layout={**LAYOUT, **layout, "height": height_px}).to_plotly_json()
        self.chart = rounded({"data": spec["data"], "layout": spec["layout"]})
        self.height_px = height_px
        fig = plt.figure(figsize=size_in)
        draw(fig)
        buf = io.StringIO()
        fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None, "Creator": "ftcsim report"})
        plt.close(fig)
        self.svg = buf.getvalue()


def merged_onsets(vlines):
    """Health changes at one time are one marker with one label: [(t, 'front_left 0, rear_right 0')]."""
    out = []
    for t, text in sorted(vlines, key=lambda v: v[0]):
        if out and abs(t - out[-1][0]) <= 1e-9 * max(1.0, abs(t)):
            out[-1] = (out[-1][0], out[-1][1] + ", " + text)
        else:
            out.append((t, text))
    return out


def lines(series, xlabel, ylabel, title, equal=False, vlines=()):
    """series: [(xs, ys, name, color, dash)] with dash None, 'dash' or 'dot'; vlines: [(t, label)] health changes,
    drawn once per time with the labels joined, and named in the legend (never over the data)."""
    finite = [y for s in series for y in s[1] if math.isfinite(y)]
    if not finite:
        return None
    xs_all = [x for s in series for x in s[0]]
    x0, x1 = min(xs_all), max(xs_all)
    lo, hi = min(finite), max(finite)
    traces, drawn = [], []
    for xs, ys, name, color, dash in series:
        idx = decimate(xs, ys, x0, x1)
        px, py = [xs[i] for i in idx], [ys[i] if math.isfinite(ys[i]) else None for i in idx]
        point = len({(a, b) for a, b in zip(px, py)}) == 1  # a set point: a cross, since a line of one point is invisible
        drawn.append((px, py, name, color, dash, point))
        traces.append(go.Scatter(x=px[:1] if point else px, y=py[:1] if point else py, name=label(name),
                                 mode="markers" if point else "lines",
                                 marker=dict(symbol="x", size=12, color=color) if point else None,
                                 line=None if point else dict(color=color, dash=DASH[dash], width=1.5)))
    onsets = merged_onsets(vlines)
    for t, text in onsets:
        traces.append(go.Scatter(x=[t, t], y=[lo, hi], mode="lines", name=label(f"t = {fmt(t, 6)} s: {text}"),
                                 line=dict(color=ONSET_COLOR, dash="dashdot", width=1), hoverinfo="name"))
    layout = dict(title=dict(text=label(title)), xaxis=dict(title=dict(text=label(xlabel))),
                  yaxis=dict(title=dict(text=label(ylabel))))
    if equal:
        layout["yaxis"].update(scaleanchor="x", scaleratio=1)

    def draw(fig):
        ax = fig.add_subplot()
        for px, py, name, color, dash, point in drawn:
            if point:
                ax.plot(px[:1], py[:1], "x", color=color, markersize=10, mew=2, label=mpl_text(name))
            else:
                ax.plot(px, [math.nan if v is None else v for v in py], MPL_DASH[dash], color=color, lw=1.2,
                        label=mpl_text(name))
        for t, text in onsets:
            ax.axvline(t, color=ONSET_COLOR, ls="-.", lw=0.9, label=mpl_text(f"t = {fmt(t, 6)} s: {text}"))
        if equal:
            ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(mpl_text(title))
        ax.set_xlabel(mpl_text(xlabel))
        ax.set_ylabel(mpl_text(ylabel))
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    return Figure(traces, layout, draw, (7.5, 3.6), 420)


def bars(labels, values, title, unit, hover=None):
    """Horizontal bars, the first on top; the label column widens to the longest label."""
    hover = hover or labels
    traces = [go.Bar(x=values, y=[label(s) for s in labels], orientation="h", marker=dict(color=COLORS[0]),
                     text=[fmt(v) for v in values], textposition="outside", cliponaxis=False,
                     hovertext=[label(h) for h in hover], hoverinfo="text+x", showlegend=False)]
    layout = dict(title=dict(text=label(title)), xaxis=dict(title=dict(text=label(unit))),
                  yaxis=dict(autorange="reversed", automargin=True, type="category"))

    def draw(fig):
        ax = fig.add_subplot()
        ys = list(range(len(values)))
        ax.set_axisbelow(True)
        ax.barh(ys, values, color=COLORS[0])
        ax.set_yticks(ys, [mpl_text(s) for s in labels], fontsize=8)
        ax.invert_yaxis()
        for y, v in zip(ys, values):
            ax.text(v, y, " " + fmt(v), va="center", fontsize=7)
        ax.set_title(mpl_text(title))
        ax.set_xlabel(mpl_text(unit))
    n = len(values)
    return Figure(traces, layout, draw, (7.5, 0.8 + 0.22 * n), 120 + 24 * n)


def bands(labels, stats, title, unit):
    """One row per group: p5..p95 as a bar, mean +- sd as a line, the median as a dot."""
    ys = [label(s) for s in labels]
    get = lambda k: [s.get(k) for s in stats]
    p5, p95, mean, sd, p50 = get("p5"), get("p95"), get("mean"), get("sd"), get("p50")
    width = [None if a is None or b is None else b - a for a, b in zip(p5, p95)]
    traces = [go.Bar(x=width, base=p5, y=ys, orientation="h", name="p5..p95", marker=dict(color="#9ecae1"),
                     hovertemplate="p5 %{base:.4g} .. p95 %{customdata:.4g}<extra>%{y}</extra>", customdata=p95),
              go.Scatter(x=mean, y=ys, mode="markers", name="mean ± sd", marker=dict(color="#08519c", symbol="line-ns-open"),
                         error_x=dict(type="data", array=sd, color="#08519c")),
              go.Scatter(x=p50, y=ys, mode="markers", name="median", marker=dict(color="#d62728", size=8))]
    layout = dict(title=dict(text=label(title)), xaxis=dict(title=dict(text=label(unit)), rangemode="tozero"),
                  yaxis=dict(autorange="reversed", automargin=True, type="category"), barmode="overlay")

    def draw(fig):
        ax = fig.add_subplot()
        y = list(range(len(labels)))
        ok = [i for i in y if p5[i] is not None and p95[i] is not None]
        ax.barh([y[i] for i in ok], [width[i] for i in ok], left=[p5[i] for i in ok], color="#9ecae1", label="p5..p95")
        ms = [i for i in y if mean[i] is not None and sd[i] is not None]
        ax.errorbar([mean[i] for i in ms], [y[i] for i in ms], xerr=[sd[i] for i in ms], fmt="|", color="#08519c",
                    label="mean ± sd")
        md = [i for i in y if p50[i] is not None]
        ax.plot([p50[i] for i in md], [y[i] for i in md], "o", color="#d62728", ms=4, label="median")
        top = max([v for v in p95 + p50 + [m + d for m, d in zip(mean, sd) if m is not None and d is not None]
                   if v is not None and math.isfinite(v)] or [1.0])
        ax.set_xlim(0, 1.05 * top if top > 0 else 1.0)  # errors and times: from zero, no group on the frame
        ax.set_yticks(y, [mpl_text(s) for s in labels], fontsize=8)
        ax.invert_yaxis()
        ax.set_title(mpl_text(title))
        ax.set_xlabel(mpl_text(unit))
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    n = len(labels)
    return Figure(traces, layout, draw, (7.5, 0.9 + 0.25 * n), 140 + 26 * n)


def log_ticks(lo, hi):
    """1, 2 and 5 times the powers of ten in [lo, hi]; lo and hi themselves if fewer than two are."""
    ticks = [k * 10.0 ** e for e in range(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1) for k in (1, 2, 5)]
    ticks = [t for t in ticks if lo * (1 - 1e-9) <= t <= hi * (1 + 1e-9)]
    return ticks if len(ticks) >= 2 else [lo, hi]


def heatmap_svg(row_vals, col_vals, cell, title, unit, lo, hi, xlabel="", ylabel=""):
    """A static heat map for report.md: cell(r, c) -> (value or None, text). Log colour scale from lo to hi, shared
    by the maps of one report; grey where no case is ok. (report.html draws its maps in the page, heatmap.js.)"""
    import matplotlib.colors as mcolors
    fig = plt.figure(figsize=(1.6 + 0.9 * max(1, len(col_vals)), 1.2 + 0.3 * len(row_vals)))
    ax = fig.add_subplot()
    ax.grid(False)
    norm = mcolors.LogNorm(vmin=lo, vmax=hi if hi > lo else lo * 10)
    cmap = matplotlib.colormaps["viridis"]
    z = [[math.nan] * len(col_vals) for _ in row_vals]
    for i, r in enumerate(row_vals):
        for j, c in enumerate(col_vals):
            v, text = cell(r, c)
            if v is not None:
                z[i][j] = max(v, lo)
            light = v is not None and sum(cmap(norm(max(v, lo)))[:3]) > 1.6
            ax.text(j, i, mpl_text(text or "–"), ha="center", va="center", fontsize=7, color="black" if light or v is None else "white")
    ax.set_facecolor("#eee")
    im = ax.imshow(z, cmap=cmap, norm=norm, aspect="auto")
    ax.set_xticks(range(len(col_vals)), [mpl_text(c) for c in col_vals], fontsize=7, rotation=30, ha="right")
    ax.set_yticks(range(len(row_vals)), [mpl_text(r) for r in row_vals], fontsize=7)
    ax.set_title(mpl_text(title), fontsize=9)
    ax.set_xlabel(mpl_text(xlabel))
    ax.set_ylabel(mpl_text(ylabel))
    bar = fig.colorbar(im, ax=ax, label=mpl_text(f"{unit} (log scale)"))
    bar.set_ticks(log_ticks(norm.vmin, norm.vmax), labels=[fmt(t, 3) for t in log_ticks(norm.vmin, norm.vmax)])
    bar.ax.minorticks_off()
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None, "Creator": "ftcsim report"})
    plt.close(fig)
    return buf.getvalue()
