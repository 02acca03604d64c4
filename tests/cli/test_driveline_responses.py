#!/usr/bin/env python3
"""CLI tests of `ptsim driveline --engage`, `--bump-n`, `--efficiency` and `--export-mechanics`.

Engagement: the JSON's `engage` object (locked, lockup_time_s, slip_energy_j,
peak_shaft_torque_nm, peak_jerk_mps3), engage.csv and the plot; a slower clutch ramp locks later
and dissipates more. The rigid model parked on a car without road resistance at rest (no B
term) locks at the closed form t* = w0 / ((T_c - T_e)/J_e + T_c/J_v) with slip energy
T_c w0 t*/2 (the unit test checks the same form to 1e-7; here to 1e-6: the CLI's rows are printed
with 17 digits but its integrator runs at the default rel_tol 1e-8).

Export: the file `--export-mechanics` writes is a model `ptsim mechanics` runs; its shaft torque
matches `ptsim driveline --backlash-rad 0`'s tip-in (the exact discrete solution) to 2e-5 of the
peak (the mechanics engine's DP5 at rel_tol 1e-8 over 2 s; measured 4.4e-6), and with backlash
the driveline's own run on the same network (the C export) to 1e-9 of the peak (the same
network and integrator: the file's 17 digits make it the same bits).

Bump: the JSON's `bump` object and bump.csv / the plot; a rectangular pulse F on the rigid car
parked (no road resistance) decelerates it at F / (m gamma) and loads the shaft with
n^2 J_up F / (r m gamma) (the exact route: to 1e-9 relative, the JSON's 17 digits). Bad input
exits 2 with one line.

usage: test_driveline_responses.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)
"""
import csv, json, math, os, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, run_ptsim, test_env

exe = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
env = test_env(src)
t = Tally()
tmp = tempfile.mkdtemp(prefix="pt_dle_")
CAR = os.path.join(src, "data", "vehicles", "compact_gasoline.yaml")


def run(cmd, *args):
    return run_ptsim(exe, env, cmd, *args, cwd=tmp)


def run_json(*args):
    rc, out, err = run("driveline", *args, "--json")
    try:
        return rc, json.loads(out), err
    except ValueError:
        return rc, None, err


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


# ---- engagement --------------------------------------------------------------------------
out = os.path.join(tmp, "eng")
rc, o, e = run("driveline", CAR, "--model", "full", "--speed-kmh", "0", "--engage", "--out", out)
t.check(rc == 0 and "lock-up at" in o, "full --engage --out: exit 0, lock-up reported (%s)" % e.strip()[:200])
for f in ("engage.csv", "engage.svg", "engage.png", "summary.json"):
    t.check(os.path.exists(os.path.join(out, f)), "--engage --out writes %s" % f)
if os.path.exists(os.path.join(out, "summary.json")):
    with open(os.path.join(out, "summary.json")) as f:
        j = json.load(f)
    eg = j.get("engage", {})
    for k in ("locked", "lockup_time_s", "slip_energy_j", "peak_shaft_torque_nm", "peak_jerk_mps3", "clutch_torque_nm"):
        t.check(k in eg, "engage JSON key %s" % k)
    r = rows(os.path.join(out, "engage.csv"))
    t.check(len(r) == 2001 and abs(float(r[0]["clutch_slip_radps"]) - 1500 * math.pi / 30) < 1e-9,
            "engage.csv: 2001 rows from 1500 rpm of slip (got %d rows)" % len(r))
    if eg.get("locked"):
        after = [x for x in r if float(x["time_s"]) > eg["lockup_time_s"] + 0.01]
        t.check(all(abs(float(x["clutch_slip_radps"])) < 1e-6 for x in after), "no slip after the lock-up")

rc1, j1, _ = run_json(CAR, "--model", "shaft", "--speed-kmh", "0", "--engage", "--clutch-torque-nm", "150")
rc2, j2, _ = run_json(CAR, "--model", "shaft", "--speed-kmh", "0", "--engage", "--clutch-torque-nm", "150",
                      "--clutch-ramp-s", "0.3")
if t.check(rc1 == 0 and rc2 == 0 and j1 and j2, "shaft --engage with and without a ramp: exit 0"):
    a, b = j1["engage"], j2["engage"]
    t.check(a["locked"] and b["locked"] and b["lockup_time_s"] > a["lockup_time_s"] and b["slip_energy_j"] > a["slip_energy_j"],
            "a ramped clutch locks later and dissipates more (%g s %g J vs %g s %g J)"
            % (b["lockup_time_s"], b["slip_energy_j"], a["lockup_time_s"], a["slip_energy_j"]))

# the rigid closed form on a car with no road resistance at rest: the B term 0 (the file's) and v = 0
rc, j, e = run_json(CAR, "--model", "rigid", "--speed-kmh", "0", "--engage", "--engine-rpm", "1200",
                    "--engine-torque-nm", "40", "--clutch-torque-nm", "120")
if t.check(rc == 0 and j is not None and j["road_resistance_nspm"] == 0.0, "rigid --engage parked: exit 0, no road resistance"):
    je = j["inertias"][0]["value"] * j["inertias"][0]["speed_ratio"] ** 2  # the whole car at engine speed
    J_E = 0.15
    jv = je - J_E
    w0, te, tc = 1200 * math.pi / 30, 40.0, 120.0
    ts = w0 / ((tc - te) / J_E + tc / jv)
    eg = j["engage"]
    t.check(abs(eg["lockup_time_s"] - ts) < 1e-6, "lock-up at the closed form %.9g s (got %.9g)" % (ts, eg["lockup_time_s"]))
    t.check(abs(eg["slip_energy_j"] - tc * w0 * ts / 2) < 1e-6 * tc * w0 * ts / 2,
            "slip energy the closed form %.9g J (got %.9g)" % (tc * w0 * ts / 2, eg["slip_energy_j"]))

# ---- export to the mechanics engine ------------------------------------------------------
d1, d2, y = os.path.join(tmp, "tip"), os.path.join(tmp, "mech"), os.path.join(tmp, "tip.yaml")
rc, o, e = run("driveline", CAR, "--model", "full", "--backlash-rad", "0", "--out", d1, "--export-mechanics", y)
t.check(rc == 0 and os.path.exists(y), "--export-mechanics writes the file (%s)" % e.strip()[:200])
rc, o, e = run("mechanics", y, "--out", d2)
if t.check(rc == 0, "ptsim mechanics runs the exported file (%s)" % e.strip()[:200]):
    m = {round(float(x["time"]) * 1e6): x for x in rows(os.path.join(d2, "mechanics.csv"))}
    a = rows(os.path.join(d1, "tip_in.csv"))
    peak = max(abs(float(x["shaft_torque_nm"])) for x in a)
    diff = max(abs(float(x["shaft_torque_nm"]) + float(m[round(float(x["time_s"]) * 1e6)]["shaft.tau"])) for x in a)
    t.check(diff < 2e-5 * peak, "the exported network's tip-in matches the driveline's to 2e-5 of the peak (%.3g)" % (diff / peak))

# with backlash: the file against the driveline's own mechanics run (the C export)
d3, d4, y2 = os.path.join(tmp, "tipb"), os.path.join(tmp, "mechb"), os.path.join(tmp, "tipb.yaml")
rc, o, e = run("driveline", CAR, "--model", "shaft", "--backlash-rad", "0.03", "--out", d3, "--export-mechanics", y2)
rc2, o2, e2 = run("mechanics", y2, "--out", d4)
if t.check(rc == 0 and rc2 == 0, "backlash: export and run (%s %s)" % (e.strip()[:100], e2.strip()[:100])):
    with open(y2) as f:
        t.check("elasto_backlash" in f.read(), "the exported shaft is an elasto-backlash")
    m = {}
    for x in rows(os.path.join(d4, "mechanics.csv")):
        m.setdefault(round(float(x["time"]) * 1e6), x)  # an event's first row: the left limit
    a = rows(os.path.join(d3, "tip_in.csv"))
    peak = max(abs(float(x["shaft_torque_nm"])) for x in a)
    diff = max(abs(float(x["shaft_torque_nm"]) + float(m[round(float(x["time_s"]) * 1e6)]["shaft.tau"])) for x in a)
    t.check(diff <= 1e-9 * peak, "the file simulates as the C export does (%.3g of the peak)" % (diff / peak))

# the engagement exported: a friction clutch the mechanics engine locks
y3 = os.path.join(tmp, "eng.yaml")
rc, o, e = run("driveline", CAR, "--model", "full", "--speed-kmh", "0", "--engage", "--export-mechanics", y3)
rc2, o2, e2 = run("mechanics", y3, "--json")
if t.check(rc == 0 and rc2 == 0, "engagement export runs (%s %s)" % (e.strip()[:100], e2.strip()[:100])):
    mj = json.loads(o2)
    t.check(any(ev["element"] == "clutch" and ev["to"] == "stuck" for ev in mj["events"]),
            "the exported clutch sticks in ptsim mechanics")

# ---- road bump -----------------------------------------------------------------------------
out = os.path.join(tmp, "bump")
rc, o, e = run("driveline", CAR, "--model", "full", "--bump-n", "1000", "--bump-s", "0.1", "--out", out)
t.check(rc == 0 and "road bump 1000 N half-sine" in o, "full --bump-n: exit 0 and reported (%s)" % e.strip()[:200])
for f in ("bump.csv", "bump.svg", "bump.png"):
    t.check(os.path.exists(os.path.join(out, f)), "--bump-n --out writes %s" % f)
if os.path.exists(os.path.join(out, "summary.json")):
    with open(os.path.join(out, "summary.json")) as f:
        b = json.load(f).get("bump", {})
    for k in ("shape", "force_n", "duration_s", "peak_shaft_torque_nm", "peak_dynamic_torque_nm", "settling_time_s",
              "settled", "peak_accel_mps2", "peak_jerk_mps3"):
        t.check(k in b, "bump JSON key %s" % k)
rc, j, e = run_json(CAR, "--model", "rigid", "--speed-kmh", "0", "--bump-n", "800", "--bump-s", "0.05", "--bump-shape", "pulse")
if t.check(rc == 0 and j is not None, "rigid pulse bump: exit 0 (%s)" % e.strip()[:200]):
    meff, n = j["inertias"][0]["value"], j["overall_ratio"]
    b = j["bump"]
    t.check(abs(b["peak_accel_mps2"] + 800 / meff) <= 1e-9 * 800 / meff,
            "pulse: deceleration F / (m gamma) = %.9g (got %.9g)" % (800 / meff, -b["peak_accel_mps2"]))
    ts = n * n * (0.15 + 0.02 + 0.02) * 800 / (0.30 * meff)
    t.check(abs(b["peak_shaft_torque_nm"] - ts) <= 1e-9 * ts, "pulse: shaft torque n^2 J_up F / (r m gamma) = %.9g (got %.9g)"
            % (ts, b["peak_shaft_torque_nm"]))

# ---- gear efficiency -----------------------------------------------------------------------
rc0, j0, _ = run_json(CAR, "--model", "full")
rc1, j1, _ = run_json(CAR, "--model", "full", "--efficiency")
if t.check(rc0 == 0 and rc1 == 0 and j0 and j1, "--efficiency: exit 0"):
    t.check(j0["gear_efficiency"] == 1.0 and abs(j1["gear_efficiency"] - 0.95) < 1e-12,
            "lossless by default, the file's 0.95 with --efficiency (got %g, %g)" % (j0["gear_efficiency"], j1["gear_efficiency"]))
    t.check(j1["final_shaft_torque_nm"] < j0["final_shaft_torque_nm"], "the lossy gears pass less torque on")

# ---- the shipped driveline graphs are the command's models ---------------------------------
# examples/bondgraph/driveline_*.yaml write the compact car's four models (first gear, 20 km/h)
# by hand; their eigenvalues equal the command's to 1e-9 relative (the files carry 17 digits)
for m in ("rigid", "clutch", "shaft", "full"):
    rc1, j1, _ = run_json(CAR, "--model", m)
    rc2, o2, e2 = run("bondgraph", os.path.join(src, "examples", "bondgraph", "driveline_%s.yaml" % m), "--linear", "--json")
    if t.check(rc1 == 0 and rc2 == 0, "driveline_%s.yaml: runs (%s)" % (m, e2.strip()[:120])):
        a = sorted((e["re"], e["im"]) for e in j1["eigenvalues"])
        b = sorted((e["re"], e["im"]) for e in json.loads(o2)["eigenvalues"])
        t.check(len(a) == len(b) and all(abs(complex(*x) - complex(*y)) <= 1e-9 * abs(complex(*x)) for x, y in zip(a, b)),
                "driveline_%s.yaml: the eigenvalues of ptsim driveline --model %s" % (m, m))
rc, o, e = run("bondgraph", os.path.join(src, "examples", "bondgraph", "engine_flywheel.yaml"), "--simulate", "--json")
t.check(rc == 0, "engine_flywheel.yaml simulates (%s)" % e.strip()[:120])

# ---- bad input -----------------------------------------------------------------------------
cases = [
    (["--model", "rigid", "--export-mechanics", "x.yaml"], "ptsim driveline: --export-mechanics: the tip-in network needs a compliant drive shaft"),
    (["--engage", "--engine-rpm", "500", "--speed-kmh", "50"], "ptsim driveline: --engine-rpm: the engine must turn faster than the gearbox input"),
    (["--engage", "--clutch-torque-nm", "-1"], "ptsim driveline: --clutch-torque-nm: must be positive"),
    (["--engage", "--clutch-ramp-s", "-1"], "ptsim driveline: --clutch-ramp-s: out of range"),
    (["--engage", "--engine-rpm", "0"], "ptsim driveline: --engine-rpm: out of range"),
    (["--bump-n", "100", "--bump-s", "0"], "ptsim driveline: --bump-s: out of range"),
    (["--bump-n", "100", "--bump-shape", "square"], "ptsim driveline: --bump-shape: unknown shape 'square'"),
]
for args, msg in cases:
    d = os.path.join(tmp, "bad")
    rc, o, e = run("driveline", CAR, *args, "--out", d)
    lines = e.strip().splitlines()
    t.check(rc == 2 and o == "" and len(lines) == 1 and lines[0].startswith(msg) and not os.path.exists(d),
            "%s: exit 2, one line '%s' (got %d, %r)" % (" ".join(args), msg, rc, e.strip()[:200]))

sys.exit(t.summary())
