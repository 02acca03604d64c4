#!/usr/bin/env python3
"""tube.py - the comparison rule of the Modelica Association's csv-compare, as the mechanics
examples use it: a test result passes against a reference result when every test point lies in a
tube around the reference.

  * Time half-width dt = rel x (t_end - t_start) of the reference run; value half-width of each
    signal dv = rel x (range + |min|) of the reference signal (range = max - min); rel = 2e-3.
  * The tube at time t: from min - dv to max + dv, where min and max are taken over the
    reference curve (piecewise linear through its rows; at an event the two rows with the same
    time make a vertical step) on [t - dt, t + dt].
  * Mode columns (names ending in .mode, .startForward, .startBackward, .stuck) are compared for
    equality at every test row farther than dt from every reference event.
  * Events are times that appear on two rows. Every test event must lie within dt of a reference
    event; the start of the run counts as an event (initialisation is one).
  * The margin of a signal is the largest fraction of dv used: max over the test points of
    max(0, y - max, min - y) / dv. A margin above 1 fails.

Usage: tube.py REFERENCE.csv TEST.csv [--rel 2e-3]   (exit 0 pass, 1 fail)
"""
import argparse
import bisect
import math
import sys

MODE_SUFFIXES = (".mode", ".startForward", ".startBackward", ".stuck")
REL_DEFAULT = 2e-3


class Series:
    """a CSV result: the header, the time column and every other column as floats"""

    def __init__(self, header, rows, what="csv"):
        if not header or header[0] != "time":
            raise ValueError("%s: the first column must be time" % what)
        self.header = header
        self.t = [r[0] for r in rows]
        self.cols = {name: [r[j] for r in rows] for j, name in enumerate(header) if j > 0}
        self.what = what
        for a, b in zip(self.t, self.t[1:]):
            if b < a:
                raise ValueError("%s: time goes back (%r after %r)" % (what, b, a))

    def events(self):
        return sorted({a for a, b in zip(self.t, self.t[1:]) if a == b})


def read_csv(path):
    with open(path) as f:
        lines = [ln.strip() for ln in f if ln.strip()]
    if not lines:
        raise ValueError("%s: empty" % path)
    header = lines[0].split(",")
    rows = []
    for n, ln in enumerate(lines[1:], start=2):
        cells = ln.split(",")
        if len(cells) != len(header):
            raise ValueError("%s:%d: %d cells, the header has %d" % (path, n, len(cells), len(header)))
        rows.append([float(c) for c in cells])
    return Series(header, rows, path)


def is_mode(name):
    return name.endswith(MODE_SUFFIXES)


def _interp(ts, ys, tau):
    """the values of the reference curve at time tau: one, or both sides of an event row pair"""
    if tau <= ts[0]:
        return [ys[0]]
    if tau >= ts[-1]:
        return [ys[-1]]
    lo = bisect.bisect_left(ts, tau)
    hi = bisect.bisect_right(ts, tau)
    if hi > lo:                      # tau is a row time (maybe twice): those values
        return ys[lo:hi]
    t0, t1 = ts[lo - 1], ts[lo]
    y0, y1 = ys[lo - 1], ys[lo]
    return [y0 + (y1 - y0) * (tau - t0) / (t1 - t0)]


def signal_margin(ts, ys, test_t, test_y, dt, dv):
    """(worst fraction of dv used, time of it) of a test signal against the reference tube"""
    worst, at = 0.0, test_t[0] if test_t else 0.0
    for t, y in zip(test_t, test_y):
        if not math.isfinite(y):
            return math.inf, t
        i0 = bisect.bisect_left(ts, t - dt)
        i1 = bisect.bisect_right(ts, t + dt)
        vals = ys[i0:i1] + _interp(ts, ys, t - dt) + _interp(ts, ys, t + dt)
        lo, hi = min(vals), max(vals)
        excess = max(0.0, y - hi, lo - y)
        used = excess / dv if dv > 0 else (0.0 if excess == 0 else math.inf)
        if used > worst:
            worst, at = used, t
    return worst, at


class Report:
    def __init__(self):
        self.margins = {}      # signal -> (fraction of tube used, time)
        self.failures = []     # one line each
        self.notes = []
        self.event_margin = 0.0

    @property
    def ok(self):
        return not self.failures

    def worst(self):
        if not self.margins:
            return ("-", 0.0, 0.0)
        name = max(self.margins, key=lambda k: self.margins[k][0])
        return (name,) + self.margins[name]

    def text(self):
        out = []
        for name, (m, at) in self.margins.items():
            out.append("  %-28s margin %.3g (t = %.6g)" % (name, m, at))
        out.append("  %-28s margin %.3g" % ("event times", self.event_margin))
        out += ["  note: " + n for n in self.notes]
        out += ["  FAIL " + f for f in self.failures]
        return "\n".join(out)


def compare(ref, test, rel=REL_DEFAULT):
    """compares Series test with Series ref; returns a Report"""
    rep = Report()
    if not ref.t or not test.t:
        rep.failures.append("%s has no rows" % (ref.what if not ref.t else test.what))
        return rep
    t_start, t_end = ref.t[0], ref.t[-1]
    dt = rel * (t_end - t_start)
    ref_events = sorted(set(ref.events()) | {t_start})
    if abs(test.t[0] - t_start) > dt or abs(test.t[-1] - t_end) > dt:
        rep.failures.append("time span %g..%g, the reference's %g..%g" % (test.t[0], test.t[-1], t_start, t_end))

    def near_ref_event(t):
        i = bisect.bisect_left(ref_events, t)
        d = min([abs(t - ref_events[j]) for j in (i - 1, i) if 0 <= j < len(ref_events)])
        return d

    for name in ref.header[1:]:
        if name not in test.cols:
            rep.failures.append("%s: missing in the test result" % name)
            continue
        ys, ty = ref.cols[name], test.cols[name]
        if is_mode(name):
            bad = None
            for t, y in zip(test.t, ty):
                if near_ref_event(t) <= dt:
                    continue
                j = bisect.bisect_right(ref.t, t) - 1
                if j < 0 or ys[j] != y:
                    bad = (t, y, ys[max(j, 0)])
                    break
            rep.margins[name] = (0.0 if bad is None else math.inf, bad[0] if bad else t_start)
            if bad:
                rep.failures.append("%s: %g at t = %.9g away from events, the reference has %g" % (name, bad[1], bad[0], bad[2]))
            continue
        lo, hi = min(ys), max(ys)
        dv = rel * ((hi - lo) + abs(lo))
        m, at = signal_margin(ref.t, ys, test.t, ty, dt, dv)
        rep.margins[name] = (m, at)
        if not m <= 1.0:
            rep.failures.append("%s: leaves the tube at t = %.9g (%.3g of the value half-width %.3g)" % (name, at, m, dv))
    for name in test.header[1:]:
        if name not in ref.cols:
            rep.notes.append("%s: not in the reference, not compared" % name)
    for te in test.events():
        d = near_ref_event(te) / dt if dt > 0 else 0.0
        rep.event_margin = max(rep.event_margin, d)
        if d > 1.0:
            rep.failures.append("event at t = %.9g: no reference event within %g s" % (te, dt))
    return rep


def main(argv):
    ap = argparse.ArgumentParser(description="csv-compare tube check of a test result against a reference")
    ap.add_argument("reference")
    ap.add_argument("test")
    ap.add_argument("--rel", type=float, default=REL_DEFAULT, help="relative tube size (default 2e-3)")
    a = ap.parse_args(argv)
    try:
        rep = compare(read_csv(a.reference), read_csv(a.test), a.rel)
    except (OSError, ValueError) as e:
        print("tube.py: %s" % e, file=sys.stderr)
        return 2
    print(rep.text())
    name, m, at = rep.worst()
    print("%s: worst margin %.3g (%s)" % ("PASS" if rep.ok else "FAIL", m, name))
    return 0 if rep.ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
