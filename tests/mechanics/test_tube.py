#!/usr/bin/env python3
"""test_tube.py - the tube check (tube.py) accepts what it must and refuses what it must: a
reference against itself passes with margin 0; a copy with one signal moved by 2 value
half-widths, or delayed by 2 time half-widths, fails; a mode that differs away from events, an
event far from every reference event, a missing column fail; an event a little off, a step
between the test's rows pass. On a synthetic signal with an event and on the First reference."""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "cli"))
import clitest  # noqa: E402
import reference  # noqa: E402
import tube  # noqa: E402

tally = clitest.Tally()
check = tally.check


def synthetic(event_s=0.5, shift_s=0.0, dy=0.0, mode_flip_at=None, extra_event=None, double_row=True, drop=None):
    """y = sin(2 pi t) + (t >= event ? 1 : 0), mode 0 -> 1 at the event; 1 s, rows every 1 ms"""
    header = ["time", "y", "m.mode"]
    rows = []
    te = event_s + shift_s
    for k in range(1001):
        t = k * 1e-3
        if double_row and abs(t - te) < 1e-12:
            continue
        if double_row and rows and rows[-1][0] < te < t:
            for side in (0, 1):
                rows.append([te, math.sin(2 * math.pi * event_s) + side + dy, float(side if te >= event_s else 1)])
        if extra_event is not None and rows and rows[-1][0] < extra_event <= t:
            y = math.sin(2 * math.pi * (extra_event - shift_s)) + (1 if extra_event >= event_s else 0) + dy
            m = 1.0 if extra_event >= event_s else 0.0
            rows.append([extra_event, y, m])
            rows.append([extra_event, y, m])
        y = math.sin(2 * math.pi * (t - shift_s)) + (1 if t >= event_s + shift_s else 0) + dy
        m = 1.0 if t >= event_s else 0.0
        if mode_flip_at is not None and abs(t - mode_flip_at) < 1e-12:
            m = 1.0 - m
        rows.append([t, y, m])
    if drop:
        header = [h for h in header if h != drop]
        rows = [[v for h, v in zip(["time", "y", "m.mode"], r) if h != drop] for r in rows]
    return tube.Series(header, rows, "synthetic")


ref = synthetic()
dt = 2e-3 * 1.0
rng_y = max(ref.cols["y"]) - min(ref.cols["y"])
dv = 2e-3 * (rng_y + abs(min(ref.cols["y"])))

r = tube.compare(ref, ref)
check(r.ok and r.worst()[1] == 0.0, "synthetic reference against itself: %s" % r.text())
check(ref.events() == [0.5], "the synthetic reference has its event row pair: %r" % ref.events())

r = tube.compare(ref, synthetic(dy=2 * dv))
check(not r.ok and r.margins["y"][0] > 1.0, "a copy moved by 2 dv fails: %s" % r.text())
r = tube.compare(ref, synthetic(dy=0.9 * dv))
check(r.ok and 0.5 < r.margins["y"][0] <= 0.9 + 1e-9, "a copy moved by 0.9 dv passes with margin ~0.9: %s" % r.text())
r = tube.compare(ref, synthetic(shift_s=2 * dt))
check(not r.ok and r.margins["y"][0] > 1.0, "a copy delayed by 2 dt fails: %s" % r.text())
r = tube.compare(ref, synthetic(mode_flip_at=0.25))
check(not r.ok and "m.mode" in " ".join(r.failures), "a mode flipped away from events fails: %s" % r.text())
r = tube.compare(ref, synthetic(mode_flip_at=0.5 + 0.5 * dt))
check(r.ok, "a mode differing within dt of an event passes: %s" % r.text())
r = tube.compare(ref, synthetic(extra_event=0.75))
check(not r.ok and any("event" in f for f in r.failures), "an event far from the reference events fails: %s" % r.text())
r = tube.compare(ref, synthetic(extra_event=0.5 + 0.5 * dt))
check(r.ok and 0.4 < r.event_margin < 0.6, "an event 0.5 dt from a reference event passes: %s" % r.text())
# a step at the crest of the sine (slope 0), late: inside the time half-width it passes
ref_crest = synthetic(event_s=0.25)
r = tube.compare(ref_crest, synthetic(event_s=0.25 + 0.6 * dt))
check(r.ok and r.margins["y"][0] < 0.1, "the step 0.6 dt late passes through the time half-width: %s" % r.text())
r = tube.compare(ref_crest, synthetic(event_s=0.25 + 1.5 * dt))
check(not r.ok, "the step 1.5 dt late fails: %s" % r.text())
r = tube.compare(ref, synthetic(event_s=0.5004, double_row=False))
check(r.ok, "a step between the test's rows (no event rows) passes: %s" % r.text())
r = tube.compare(ref, synthetic(drop="y"))
check(not r.ok and "missing" in " ".join(r.failures), "a missing column fails: %s" % r.text())

r = tube.compare(ref, tube.Series(["time", "y", "m.mode"], [], "empty"))
check(not r.ok and "no rows" in " ".join(r.failures), "an empty test result fails: %s" % r.text())

# a sparse reference (rows every 10 ms, wider than the 4 ms window): the tube interpolates it
sparse = tube.Series(["time", "y"], [[k * 0.01, 3.0 * k * 0.01] for k in range(101)], "sparse")
dense = tube.Series(["time", "y"], [[k * 0.001, 3.0 * k * 0.001] for k in range(1001)], "dense")
try:
    r = tube.compare(sparse, dense)
    check(r.ok and r.margins["y"][0] < 1e-9, "a dense test on a sparse linear reference passes: %s" % r.text())
except ValueError as e:
    check(False, "a dense test on a sparse linear reference: %s" % e)

# the First reference (closed form) against itself and against a copy with one signal moved
sys_, (rows, _) = reference.solve(reference.First)
header = ["time"] + list(sys_.columns)
first = tube.Series(header, [[t] + list(v) for t, v, _ in rows], "first")
r = tube.compare(first, first)
check(r.ok and r.worst()[1] == 0.0, "First against itself: %s" % r.text())
w = first.cols["inertia3.w"]
dv_w = 2e-3 * ((max(w) - min(w)) + abs(min(w)))
moved = tube.Series(header, [[t] + [x + (2 * dv_w if j == 3 else 0.0) for j, x in enumerate(v)] for t, v, _ in rows], "moved")
r = tube.compare(first, moved)
check(not r.ok and r.margins["inertia3.w"][0] > 1.0 and r.margins["inertia3.phi"][0] == 0.0,
      "First with inertia3.w moved by 2 dv fails on that signal only: %s" % r.text())

sys.exit(tally.summary())
