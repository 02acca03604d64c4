#!/usr/bin/env python3
"""test_reference.py REFDIR - physical properties of the reference solutions (REFDIR/STEM.csv from
reference.py), checks that do not depend on how they were computed:
  * momentum: the friction and freewheel torques are internal, so the total angular momentum of
    CoupledClutches, of OneWayClutch, and of Friction before the brake engages changes only by
    the integral of the drive torque (closed forms below);
  * modes and speeds agree: stuck means zero relative speed, forward sliding a positive one;
  * energy: the Backlash pendula never gain energy (spring energy plus kinetic energy);
  * the model files list the reference's columns and run times;
  * the modes the description fixes: CoupledClutches' clutch1 free after 1.25 s, clutch2 and
    clutch3 free before 0.4 s and 0.9 s; SimpleGearShift's brake stuck and clutch free before the
    shift and the clutch locked after it; LossyGearDemo1's gear starting backward at t = 0."""
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "cli"))
import clitest  # noqa: E402
import reference  # noqa: E402
import tube  # noqa: E402

tally = clitest.Tally()
check = tally.check


def load(refdir, stem):
    return tube.read_csv(os.path.join(refdir, stem + ".csv"))


def rows(s):
    """(t, {column: value}) per row, with the row's event side: 0 grid, -1 left, +1 right"""
    out = []
    n = len(s.t)
    for i, t in enumerate(s.t):
        side = -1 if i + 1 < n and s.t[i + 1] == t else (1 if i > 0 and s.t[i - 1] == t else 0)
        out.append((t, {k: v[i] for k, v in s.cols.items()}, side))
    return out


def worst(values):
    return max(values) if values else 0.0


def model_files():
    """each example file lists the reference's columns in its outputs and has its run times (the
    files' flow list and two keys read with a pattern: no YAML parser needed for that)"""
    src = os.path.dirname(os.path.dirname(HERE))
    for cls in reference.SYSTEMS:
        path = os.path.join(src, "examples", "mechanics", cls.stem + ".yaml")
        text = open(path).read()
        m = re.search(r"^outputs:\s*\[(.*?)\]", text, re.S | re.M)
        outs = [o.strip() for o in m.group(1).split(",")] if m else []
        check(outs == list(cls.columns), "%s: outputs %s, the reference has %s" % (path, outs, list(cls.columns)))
        for key, want in (("t_end_s", cls.t_end), ("dt_out_s", cls.dt_out)):
            m = re.search(r"^\s+%s:\s*(\S+)" % key, text, re.M)
            check(m is not None and float(m.group(1)) == want, "%s: %s is %s, the reference uses %g"
                  % (path, key, m.group(1) if m else "missing", want))


def main(refdir):
    model_files()
    # CoupledClutches: sum of J w = 10 + int_0^t 10 sin(10 pi s) ds, J = 1 each
    cc = load(refdir, "coupled_clutches")
    err = []
    for t, r, _ in rows(cc):
        w1 = r["J1.w"]
        w2 = w1 + r["clutch1.w_rel"]
        w3 = w2 + r["clutch2.w_rel"]
        w4 = w3 + r["clutch3.w_rel"]
        err.append(abs(w1 + w2 + w3 + w4 - (10.0 + (1.0 - math.cos(10.0 * math.pi * t)) / math.pi)))
    check(worst(err) < 1e-8, "CoupledClutches momentum balance off by %.3g" % worst(err))
    for k, t_on in ((1, None), (2, 0.4), (3, 0.9)):
        name = "clutch%d" % k
        bad = [t for t, r, side in rows(cc) if side == 0 and (
            (t_on is not None and t < t_on and r[name + ".mode"] != 2)
            or (t_on is not None and t > t_on and r[name + ".mode"] == 2)
            or (k == 1 and ((t < 1.25 and r[name + ".mode"] == 2) or (t > 1.25 and r[name + ".mode"] != 2))))]
        check(not bad, "CoupledClutches %s free exactly while its normal force is zero (first bad t %s)"
              % (name, bad[:1]))
    sign_check(cc, [("clutch%d" % k, "clutch%d.w_rel" % k) for k in (1, 2, 3)], "CoupledClutches")

    # OneWayClutch: w_in + w_out = -0.5 + int 10 sin(6 pi s) ds; w_rel never negative
    ow = load(refdir, "one_way_clutch")
    err, neg = [], []
    for t, r, _ in rows(ow):
        w_in = r["inertiaIn.w"]
        err.append(abs(2.0 * w_in + r["oneWayClutch.w_rel"] - (-0.5 + 10.0 / (6.0 * math.pi) * (1.0 - math.cos(6.0 * math.pi * t)))))
        neg.append(-r["oneWayClutch.w_rel"])
    check(worst(err) < 1e-8, "OneWayClutch momentum balance off by %.3g" % worst(err))
    check(worst(neg) < 1e-9, "OneWayClutch w_rel never negative (min %.3g)" % -worst(neg))

    # Friction before 0.5 s (brake free): 1 w3 + 0.05 w2 + 1 w1 = 194.5 + 2 (1 - cos(100 t))
    fr = load(refdir, "friction")
    err = []
    for t, r, side in rows(fr):
        if t > 0.5 or (t == 0.5 and side > 0):
            continue
        w3 = r["inertia3.w"]
        w2 = w3 + r["clutch.w_rel"]
        w1 = w2 + r["spring.w_rel"]
        err.append(abs(w3 + 0.05 * w2 + w1 - (194.5 + 2.0 * (1.0 - math.cos(100.0 * t)))))
    check(worst(err) < 1e-8, "Friction momentum balance before the brake off by %.3g" % worst(err))
    check(all(r["brake.mode"] == 2 for t, r, side in rows(fr) if t < 0.5), "Friction brake free before 0.5 s")
    check(all(r["brake.mode"] != 2 for t, r, side in rows(fr) if t > 0.5), "Friction brake engaged after 0.5 s")
    sign_check(fr, [("clutch", "clutch.w_rel")], "Friction")

    # LossyGearDemo1/2: mode and speed agree; both start backward at t = 0
    for stem in ("lossy_gear_demo1", "lossy_gear_demo2"):
        lg = load(refdir, stem)
        sign_check(lg, [("gear", "Inertia2.w")], stem)
        first_moving = next(r["gear.mode"] for t, r, side in rows(lg) if side == 0 and t > 0)
        check(first_moving == -1, "%s: the gear rolls backward first (mode %g)" % (stem, first_moving))
    lg2 = load(refdir, "lossy_gear_demo2")
    check(all(r["gear.mode"] == r["bearingFriction.mode"] for _, r, _ in rows(lg2)),
          "LossyGearDemo2: gear and bearing friction share their mode")

    # SimpleGearShift: brake stuck and clutch free before the shift, clutch locked at the end;
    # stuck brake means the ring (engine.w + clutch.w_rel) at rest
    sg = load(refdir, "simple_gear_shift")
    rs = rows(sg)
    check(all(r["brake.mode"] == 0 and r["clutch.mode"] == 2 for t, r, s in rs if t < 2.0),
          "SimpleGearShift: brake stuck and clutch free before 2 s")
    check(rs[-1][1]["clutch.mode"] == 0 and rs[-1][1]["brake.mode"] == 2, "SimpleGearShift: direct drive at the end")
    ring = [abs(r["engine.w"] + r["clutch.w_rel"]) for t, r, s in rs if r["brake.mode"] == 0 and s == 0]
    check(worst(ring) < 1e-9, "SimpleGearShift: ring at rest while the brake is stuck (%.3g)" % worst(ring))
    sign_check(sg, [("clutch", "clutch.w_rel")], "SimpleGearShift")

    # Backlash: energy never grows
    bl = load(refdir, "backlash")
    J, c, b = 5.0, 2e4, math.pi / 4.0
    for name in ("springDamper", "elastoBacklash"):
        gap = 0.0 if name == "springDamper" else b / 2.0
        e = [0.5 * J * r[name + ".w_rel"] ** 2 + 0.5 * c * max(abs(r[name + ".phi_rel"]) - gap, 0.0) ** 2
             for _, r, _ in rows(bl)]
        rise = worst([b_ - a_ for a_, b_ in zip(e, e[1:])])
        check(rise < 1e-9 * e[0], "Backlash %s: energy never rises (largest rise %.3g J)" % (name, rise))
        check(e[-1] < 0.5 * e[0], "Backlash %s: energy is dissipated (%.3g of %.3g J left)" % (name, e[-1], e[0]))
    return tally.summary()


def sign_check(s, pairs, what):
    """on grid rows: mode 0 -> |speed| < 1e-9, mode +1 -> speed >= -1e-9, -1 -> speed <= 1e-9"""
    for elem, speed in pairs:
        bad = []
        for t, r, side in rows(s):
            if side != 0:
                continue
            m, v = r[elem + ".mode"], r[speed]
            if (m == 0 and abs(v) > 1e-9) or (m == 1 and v < -1e-9) or (m == -1 and v > 1e-9):
                bad.append((t, m, v))
        check(not bad, "%s %s: mode and speed agree (first disagreement %s)" % (what, elem, bad[:1]))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: test_reference.py REFDIR", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
