#!/usr/bin/env python3
"""plot_reference.py - the figures of docs/mechanics.md: each example's reference result (from
reference.py) drawn as SVG by hand, one panel per continuous signal over time and one panel with
the friction modes as step traces.

Usage: plot_reference.py [--ref DIR] [--out DIR] [STEM ...]
  --ref DIR   read DIR/STEM.csv (written by reference.py); default: solve in-process
  --out DIR   default docs/img/mechanics under the repository
"""
import argparse
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import reference  # noqa: E402
import tube  # noqa: E402

WIDTH = 760
PANEL_H = 110
GAP = 34
LEFT = 70
RIGHT = 16
TOP = 34
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def nice_ticks(lo, hi, n=5):
    """round tick values covering [lo, hi] (1-2-5 steps)"""
    if hi <= lo:
        hi = lo + 1.0 if lo == 0 else lo + abs(lo) * 0.1
    raw = (hi - lo) / n
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    ticks = []
    v = first
    while v <= hi + 1e-9 * step:
        ticks.append(0.0 if abs(v) < step * 1e-9 else v)
        v += step
    return ticks, step


def fmt_tick(v, step):
    """as many decimals as the tick step needs"""
    digits = 0
    while digits < 8 and abs(step * 10 ** digits - round(step * 10 ** digits)) > 1e-6 * step * 10 ** digits:
        digits += 1
    return ("%." + str(digits) + "f") % v


def decimate(ts, ys, t0, t1, buckets):
    """keeps per horizontal pixel the first, lowest, highest and last point, in time order"""
    out = []
    cur = None
    group = []
    for t, y in zip(ts, ys):
        b = int((t - t0) / (t1 - t0) * buckets) if t1 > t0 else 0
        if b != cur and group:
            keep = {0, len(group) - 1,
                    min(range(len(group)), key=lambda i: group[i][1]),
                    max(range(len(group)), key=lambda i: group[i][1])}
            out += [group[i] for i in sorted(keep)]
            group = []
        cur = b
        group.append((t, y))
    if group:
        keep = {0, len(group) - 1, min(range(len(group)), key=lambda i: group[i][1]),
                max(range(len(group)), key=lambda i: group[i][1])}
        out += [group[i] for i in sorted(keep)]
    return out


def esc(s):
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def panel(svg, y0, ts, series, t0, t1, title, step_trace=False):
    """one panel at vertical offset y0: series = [(name, values)]"""
    pw = WIDTH - LEFT - RIGHT
    vals = [v for _, ys in series for v in ys]
    lo, hi = min(vals), max(vals)
    if step_trace:
        lo, hi = min(lo, -1.0), max(hi, 1.0)
    pad = 0.05 * (hi - lo) if hi > lo else 0.5
    yt, ystep = nice_ticks(lo - pad, hi + pad, 4)
    lo, hi = min(yt[0], lo - pad), max(yt[-1], hi + pad)
    if step_trace:
        yt, ystep = [v for v in range(int(math.floor(lo)), int(math.ceil(hi)) + 1)], 1.0

    def px(t):
        return LEFT + (t - t0) / (t1 - t0) * pw

    def py(v):
        return y0 + PANEL_H - (v - lo) / (hi - lo) * PANEL_H

    svg.append('<rect x="%d" y="%.1f" width="%d" height="%d" fill="none" stroke="#444"/>' % (LEFT, y0, pw, PANEL_H))
    for v in yt:
        if lo <= v <= hi:
            y = py(v)
            svg.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (LEFT, y, LEFT + pw, y))
            svg.append('<text x="%d" y="%.1f" text-anchor="end" font-size="10">%s</text>'
                       % (LEFT - 4, y + 3.5, fmt_tick(v, ystep)))
    xt, xstep = nice_ticks(t0, t1, 6)
    for v in xt:
        x = px(v)
        svg.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#444"/>' % (x, y0 + PANEL_H, x, y0 + PANEL_H + 4))
        svg.append('<text x="%.1f" y="%.1f" text-anchor="middle" font-size="10">%s</text>'
                   % (x, y0 + PANEL_H + 15, fmt_tick(v, xstep)))
    svg.append('<text x="%d" y="%.1f" font-size="11" font-weight="bold">%s</text>' % (LEFT, y0 - 5, esc(title)))
    lx = LEFT + pw
    for k, (name, ys) in enumerate(reversed(series)):
        if len(series) > 1:
            c = COLORS[(len(series) - 1 - k) % len(COLORS)]
            svg.append('<text x="%d" y="%.1f" text-anchor="end" font-size="10" fill="%s">%s</text>'
                       % (lx, y0 - 5, c, esc(name)))
            lx -= 7 * len(name) + 14
    for k, (name, ys) in enumerate(series):
        if step_trace:
            pts = [(t, y) for i, (t, y) in enumerate(zip(ts, ys)) if i in (0, len(ts) - 1) or y != ys[i - 1]]
        else:
            pts = decimate(ts, ys, t0, t1, pw // 2)
        if step_trace:
            stepped = []
            for i, (t, y) in enumerate(pts):
                if i:
                    stepped.append((t, pts[i - 1][1]))
                stepped.append((t, y))
            pts = stepped
        d = " ".join("%.1f,%.1f" % (px(t), py(y)) for t, y in pts)
        svg.append('<polyline fill="none" stroke="%s" stroke-width="1.2" points="%s"/>' % (COLORS[k % len(COLORS)], d))


def plot(name, series_obj, path):
    ts = series_obj.t
    t0, t1 = ts[0], ts[-1]
    cont = [h for h in series_obj.header[1:] if not tube.is_mode(h)]
    modes = [h for h in series_obj.header[1:] if h.endswith(".mode") or h.endswith(".stuck")]
    n = len(cont) + (1 if modes else 0)
    height = TOP + n * (PANEL_H + GAP) + 20
    svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d" '
           'font-family="sans-serif">' % (WIDTH, height, WIDTH, height),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="18" font-size="13" font-weight="bold">%s: reference solution</text>' % (LEFT, esc(name))]
    y0 = TOP + 10
    for h in cont:
        panel(svg, y0, ts, [(h, series_obj.cols[h])], t0, t1, h)
        y0 += PANEL_H + GAP
    if modes:
        panel(svg, y0, ts, [(h, series_obj.cols[h]) for h in modes], t0, t1,
              "modes (-1 backward, 0 stuck, 1 forward, 2 free)", step_trace=True)
        y0 += PANEL_H + GAP
    svg.append('<text x="%d" y="%d" text-anchor="middle" font-size="11">time (s)</text>'
               % (LEFT + (WIDTH - LEFT - RIGHT) // 2, height - 6))
    svg.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(svg) + "\n")


def main(argv):
    ap = argparse.ArgumentParser(description="SVG figures of the mechanics reference solutions")
    ap.add_argument("stems", nargs="*")
    ap.add_argument("--ref", help="directory of reference CSVs (reference.py all --out DIR)")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.dirname(HERE)), "docs", "img", "mechanics"))
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    for stem in a.stems or [s.stem for s in reference.SYSTEMS]:
        cls = reference.BY_STEM[stem]
        if a.ref:
            ser = tube.read_csv(os.path.join(a.ref, stem + ".csv"))
        else:
            s, (rows, _) = reference.solve(cls)
            ser = tube.Series(["time"] + list(s.columns), [[t] + list(v) for t, v, _ in rows], stem)
        path = os.path.join(a.out, stem + ".svg")
        plot(cls.name, ser, path)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
