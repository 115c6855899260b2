"""Small SVG charts for the report: line plots, heat maps, bar charts and bands. Stdlib only, deterministic.

Every number drawn is rounded to 0.1 px, so that the same data gives the same bytes. Long series are decimated
per pixel column (decimate()): each column keeps its first, last, lowest and highest point, so the drawn line
differs from the full one by less than one pixel (PIXEL_TOLERANCE).
"""
import html
import math

PIXEL_TOLERANCE = 1.0  # [px] the largest distance between the decimated and the full line
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
# Viridis at five stops, for heat maps (low -> high).
VIRIDIS = [(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)]
FONT = "font-family='DejaVu Sans, Arial, sans-serif'"


def esc(text):
    """Text for SVG and HTML: escaped, so that names like rear_left and <, & draw as written."""
    return html.escape(str(text), quote=True)


def f1(v):
    return f"{v:.1f}".rstrip("0").rstrip(".") if abs(v) < 1e9 else "0"


def fmt(v, digits=3):
    """A number for labels: `digits` significant digits, %g style."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return f"{v:.{digits}g}"


def nice_ticks(lo, hi, n=5):
    """About n round tick values covering [lo, hi]."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return [lo]
    raw = (hi - lo) / n
    mag = 10 ** math.floor(math.log10(raw))
    step = min((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), default=10 * mag)
    first = math.ceil(lo / step - 1e-9) * step
    nice_ticks.digits = max(3, int(math.ceil(math.log10(max(abs(lo), abs(hi)) / step))) + 1)
    ticks, t = [], first
    while t <= hi + 1e-9 * step:
        ticks.append(0.0 if abs(t) < 1e-12 * step else t)
        t += step
    return ticks


def padded(lo, hi, equal_min_span=None):
    """[lo, hi] widened by 4 %; a flat range gets a span so that its ticks do not pile up."""
    if hi - lo <= 0:
        span = equal_min_span or max(abs(hi), 1.0) * 0.1
        return lo - span / 2, hi + span / 2
    pad = 0.04 * (hi - lo)
    return lo - pad, hi + pad


def decimate(xs, ys, x0, x1, width_px):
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


class Axes:
    """One plot area with linear axes; draws into a list of SVG elements."""

    def __init__(self, width, height, xlim, ylim, xlabel, ylabel, title, equal=False):
        self.w, self.h = width, height
        self.left, self.right, self.top, self.bottom = 70, 20, 30, 48
        self.pw, self.ph = width - self.left - self.right, height - self.top - self.bottom
        (self.x0, self.x1), (self.y0, self.y1) = xlim, ylim
        if equal:  # one metre is as long on both axes: widen the shorter range
            sx = (self.x1 - self.x0) / self.pw
            sy = (self.y1 - self.y0) / self.ph
            s = max(sx, sy)
            cx, cy = (self.x0 + self.x1) / 2, (self.y0 + self.y1) / 2
            self.x0, self.x1 = cx - s * self.pw / 2, cx + s * self.pw / 2
            self.y0, self.y1 = cy - s * self.ph / 2, cy + s * self.ph / 2
        self.el = [f"<text x='{f1(width / 2)}' y='18' text-anchor='middle' font-size='14' {FONT}>{esc(title)}</text>"]
        self.legend = []
        self._frame(xlabel, ylabel)

    def X(self, x):
        return self.left + (x - self.x0) / (self.x1 - self.x0) * self.pw

    def Y(self, y):
        return self.top + self.ph - (y - self.y0) / (self.y1 - self.y0) * self.ph

    def _frame(self, xlabel, ylabel):
        e = self.el
        for t in nice_ticks(self.x0, self.x1, max(2, int(self.pw / 90))):
            x = f1(self.X(t))
            e.append(f"<line x1='{x}' y1='{self.top}' x2='{x}' y2='{self.top + self.ph}' stroke='#ddd'/>")
            e.append(f"<text x='{x}' y='{self.top + self.ph + 16}' text-anchor='middle' font-size='11' {FONT}>{fmt(t, nice_ticks.digits)}</text>")
        for t in nice_ticks(self.y0, self.y1, max(2, int(self.ph / 50))):
            y = f1(self.Y(t))
            e.append(f"<line x1='{self.left}' y1='{y}' x2='{self.left + self.pw}' y2='{y}' stroke='#ddd'/>")
            e.append(f"<text x='{self.left - 6}' y='{y}' dy='4' text-anchor='end' font-size='11' {FONT}>{fmt(t, nice_ticks.digits)}</text>")
        e.append(f"<rect x='{self.left}' y='{self.top}' width='{self.pw}' height='{self.ph}' fill='none' stroke='#444'/>")
        e.append(f"<text x='{f1(self.left + self.pw / 2)}' y='{self.h - 8}' text-anchor='middle' font-size='12' {FONT}>{esc(xlabel)}</text>")
        e.append(f"<text transform='translate(14,{f1(self.top + self.ph / 2)}) rotate(-90)' text-anchor='middle' font-size='12' {FONT}>{esc(ylabel)}</text>")

    def line(self, xs, ys, label, color, dash=None, width=1.5):
        idx = decimate(xs, ys, self.x0, self.x1, self.pw)
        pts = [f"{f1(self.X(xs[i]))},{f1(self.Y(ys[i]))}" for i in idx]
        d = f" stroke-dasharray='{dash}'" if dash else ""
        if len(set(pts)) == 1:  # a point (a set-point reference): a cross, since a line of one point is invisible
            x, y = (float(v) for v in pts[0].split(","))
            self.el.append(f"<path d='M{f1(x - 6)},{f1(y - 6)}L{f1(x + 6)},{f1(y + 6)}M{f1(x - 6)},{f1(y + 6)}"
                           f"L{f1(x + 6)},{f1(y - 6)}' stroke='{color}' stroke-width='2'/>")
        else:
            self.el.append(f"<polyline points='{' '.join(pts)}' fill='none' stroke='{color}' stroke-width='{width}'{d}/>")
        if label:
            self.legend.append((label, color, dash))

    def vline(self, x, label, color="#888"):
        if self.x0 <= x <= self.x1:
            px = f1(self.X(x))
            self.el.append(f"<line x1='{px}' y1='{self.top}' x2='{px}' y2='{self.top + self.ph}' stroke='{color}' stroke-dasharray='4 3'/>")
            self.el.append(f"<text x='{px}' y='{self.top + 12}' dx='3' font-size='10' fill='{color}' {FONT}>{esc(label)}</text>")

    def svg(self):
        e = list(self.el)
        if self.legend:
            e.append(f"<rect x='{self.left + self.pw - 196}' y='{self.top + 4}' width='192' height='{15 * len(self.legend) + 6}' "
                     "fill='white' fill-opacity='0.85' stroke='#ccc'/>")
        for k, (label, color, dash) in enumerate(self.legend):
            y = self.top + 14 + 15 * k
            x = self.left + self.pw - 190
            d = f" stroke-dasharray='{dash}'" if dash else ""
            e.append(f"<line x1='{x}' y1='{y}' x2='{x + 22}' y2='{y}' stroke='{color}' stroke-width='2'{d}/>")
            e.append(f"<text x='{x + 27}' y='{y}' dy='4' font-size='11' {FONT}>{esc(label)}</text>")
        return wrap(self.w, self.h, e)


def wrap(w, h, elements):
    body = "\n".join(elements)
    return (f"<svg xmlns='http://www.w3.org/2000/svg' width='{w}' height='{h}' viewBox='0 0 {w} {h}'>\n"
            f"<rect width='{w}' height='{h}' fill='white'/>\n{body}\n</svg>\n")


def lines_plot(series, xlabel, ylabel, title, width=640, height=320, equal=False, vlines=()):
    """series: [(xs, ys, label, color, dash)]."""
    xs_all = [x for s in series for x in s[0]]
    ys_all = [y for s in series for y in s[1] if math.isfinite(y)]
    if not xs_all or not ys_all:
        return wrap(width, 40, [f"<text x='10' y='24' font-size='12' {FONT}>{esc(title)}: no data</text>"])
    xlim = (min(xs_all), max(xs_all)) if not equal else padded(min(xs_all), max(xs_all), 1.0)
    ylim = padded(min(ys_all), max(ys_all), 1.0 if equal else None)
    if xlim[1] <= xlim[0]:
        xlim = padded(*xlim)
    ax = Axes(width, height, xlim, ylim, xlabel, ylabel, title, equal=equal)
    for x, label in vlines:
        ax.vline(x, label)
    for xs, ys, label, color, dash in series:
        ax.line(xs, ys, label, color, dash)
    return ax.svg()


def color_of(t):
    """Viridis at t in [0, 1]."""
    t = min(1.0, max(0.0, t)) * (len(VIRIDIS) - 1)
    i = min(int(t), len(VIRIDIS) - 2)
    u = t - i
    c = [round(a + (b - a) * u) for a, b in zip(VIRIDIS[i], VIRIDIS[i + 1])]
    return "#%02x%02x%02x" % tuple(c), (0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]) > 140


def heatmap(rows, cols, cell, title, unit, lo, hi):
    """cell(r, c) -> (value or None, text, tooltip). Log colour scale from lo to hi (shared between maps)."""
    cw, ch, left, top = 70, 24, 190, 40
    w, h = max(left + cw * len(cols) + 20, int(len(title) * 7.5) + 20, left + 280), top + ch * len(rows) + 70
    e = [f"<text x='{f1(w / 2)}' y='18' text-anchor='middle' font-size='14' {FONT}>{esc(title)}</text>"]
    llo, lhi = math.log10(lo), math.log10(hi) if hi > lo else math.log10(lo) + 1
    for j, c in enumerate(cols):
        e.append(f"<text x='{left + cw * j + cw // 2}' y='{top - 6}' text-anchor='middle' font-size='11' {FONT}>{esc(c)}</text>")
    for i, r in enumerate(rows):
        y = top + ch * i
        e.append(f"<text x='{left - 6}' y='{y + ch // 2}' dy='4' text-anchor='end' font-size='11' {FONT}>{esc(r)}</text>")
        for j, c in enumerate(cols):
            v, text, tip = cell(r, c)
            x = left + cw * j
            if v is None:
                e.append(f"<rect x='{x}' y='{y}' width='{cw}' height='{ch}' fill='#eee' stroke='white'><title>{esc(tip)}</title></rect>")
            else:
                fill, light = color_of((math.log10(max(v, lo)) - llo) / (lhi - llo) if lhi > llo else 0.5)
                e.append(f"<rect x='{x}' y='{y}' width='{cw}' height='{ch}' fill='{fill}' stroke='white'><title>{esc(tip)}</title></rect>")
                e.append(f"<text x='{x + cw // 2}' y='{y + ch // 2}' dy='4' text-anchor='middle' font-size='10' fill='{'black' if light else 'white'}' {FONT}>{esc(text)}</text>")
    # Colour bar.
    by = top + ch * len(rows) + 24
    for k in range(50):
        fill, _ = color_of(k / 49)
        e.append(f"<rect x='{left + k * 4}' y='{by}' width='4' height='10' fill='{fill}'/>")
    e.append(f"<text x='{left}' y='{by + 24}' font-size='10' {FONT}>{fmt(lo, 4)}</text>")
    e.append(f"<text x='{left + 200}' y='{by + 24}' text-anchor='end' font-size='10' {FONT}>{fmt(hi, 4)} {esc(unit)} (log scale)</text>")
    return wrap(w, h, e)


LABEL_CHARS = 64  # row labels of bar and band charts are cut to this many characters
BAR_LABEL_CHARS = 110  # bar charts widen their label column up to this many characters
LABEL_PX_PER_CHAR = 6.3  # the width of a character of the 11-px sans-serif labels, on average [px]


def row_chart(labels, title, width, bh, bottom, cut=LABEL_CHARS):
    """The frame of a chart with one labelled row each: (labels cut to `cut` characters, height, elements)."""
    labels = [lab if len(lab) <= cut else lab[:cut - 1] + "…" for lab in labels]
    e = [f"<text x='{f1(width / 2)}' y='18' text-anchor='middle' font-size='14' {FONT}>{esc(title)}</text>"]
    return labels, 34 + bh * len(labels) + bottom, e


def bars(labels, values, title, unit, width=760):
    """Horizontal bars, largest first as given. The label column widens to its longest label (up to
    BAR_LABEL_CHARS), so that a label's last part, often the value that varies, is not cut."""
    bh, top = 18, 34
    longest = min(BAR_LABEL_CHARS, max([len(lab) for lab in labels] or [0]))
    left = max(420, int(LABEL_PX_PER_CHAR * longest) + 12)
    width = max(width, left + 240)
    labels, h, e = row_chart(labels, title, width, bh, 40, cut=BAR_LABEL_CHARS)
    vmax = max([v for v in values if v is not None and math.isfinite(v)] or [1.0]) or 1.0
    pw = width - left - 90
    for i, (lab, v) in enumerate(zip(labels, values)):
        y = top + bh * i
        e.append(f"<text x='{left - 6}' y='{y + bh // 2}' dy='4' text-anchor='end' font-size='11' {FONT}>{esc(lab)}</text>")
        if v is not None and math.isfinite(v):
            e.append(f"<rect x='{left}' y='{y + 2}' width='{f1(max(0.5, v / vmax * pw))}' height='{bh - 4}' fill='{COLORS[0]}'/>")
            e.append(f"<text x='{f1(left + v / vmax * pw + 4)}' y='{y + bh // 2}' dy='4' font-size='10' {FONT}>{fmt(v)}</text>")
    e.append(f"<text x='{left + pw // 2}' y='{h - 10}' text-anchor='middle' font-size='12' {FONT}>{esc(unit)}</text>")
    return wrap(width, h, e)


def bands(labels, stats, title, unit, width=760):
    """One row per group: p5..p95 as a bar, the median as a dot, mean +- sd as a line."""
    bh, left, top = 22, 420, 34
    labels, h, e = row_chart(labels, title, width, bh, 50)
    vals = [v for s in stats for v in (s.get("p5"), s.get("p95"), s.get("mean")) if v is not None and math.isfinite(v)]
    lo, hi = (min(vals), max(vals)) if vals else (0.0, 1.0)
    lo, hi = padded(lo, hi)
    pw = width - left - 30
    X = lambda v: left + (v - lo) / (hi - lo) * pw
    for t in nice_ticks(lo, hi, 5):
        e.append(f"<line x1='{f1(X(t))}' y1='{top}' x2='{f1(X(t))}' y2='{top + bh * len(labels)}' stroke='#ddd'/>")
        e.append(f"<text x='{f1(X(t))}' y='{top + bh * len(labels) + 14}' text-anchor='middle' font-size='10' {FONT}>{fmt(t, nice_ticks.digits)}</text>")
    for i, (lab, s) in enumerate(zip(labels, stats)):
        y = top + bh * i + bh // 2
        e.append(f"<text x='{left - 6}' y='{y}' dy='4' text-anchor='end' font-size='11' {FONT}>{esc(lab)}</text>")
        if s.get("p5") is not None and s.get("p95") is not None:
            e.append(f"<rect x='{f1(X(s['p5']))}' y='{y - 5}' width='{f1(max(0.5, X(s['p95']) - X(s['p5'])))}' height='10' fill='#9ecae1'/>")
        if s.get("mean") is not None and s.get("sd") is not None:
            e.append(f"<line x1='{f1(X(s['mean'] - s['sd']))}' y1='{y}' x2='{f1(X(s['mean'] + s['sd']))}' y2='{y}' stroke='#08519c' stroke-width='2'/>")
        if s.get("p50") is not None:
            e.append(f"<circle cx='{f1(X(s['p50']))}' cy='{y}' r='3.5' fill='#d62728'/>")
    e.append(f"<text x='{left + pw // 2}' y='{h - 10}' text-anchor='middle' font-size='12' {FONT}>{esc(unit)}: p5..p95 (bar), mean ± sd (line), median (dot)</text>")
    return wrap(width, h, e)
