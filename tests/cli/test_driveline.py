#!/usr/bin/env python3
"""CLI tests of `ptsim driveline`: the --json keys (model, gear, states, natural_frequencies_hz,
damping_ratios, mode_shapes, frf {f_hz, magnitude, phase_deg}, peak_shaft_torque_nm,
overshoot_pct, settling_time_s, peak_jerk_mps3); the numbers of the compact car against closed
forms computed here from its file (MODELS 6.1 and 6.3): the rigid model's real mode is the road
load's time constant m gamma / (2 C v) (gamma the mass factor of Gillespie eq. 2-8, C = rho Cd A
/ 2, no linear term in this file), its static shaft-torque gain is the overall ratio n; the
parked, undamped shaft model is the free-free two-inertia chain, w_n = sqrt(k' (J1 + J2') /
(J1 J2')) with k' = k / n^2 and J2' = (m r^2 + J_w) / n^2; the --out files ("done means":
modes, Bode plot, tip-in); a tip-out mirrors a tip-in (the model is linear); backlash raises the
peak shaft torque; the bad-input classes exit 2 with one line.

usage: test_driveline.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)
"""
import json, math, os, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, run_ptsim, test_env

exe = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
env = test_env(src)
t = Tally()
tmp = tempfile.mkdtemp(prefix="pt_dl_")
CAR = os.path.join(src, "data", "vehicles", "compact_gasoline.yaml")

# the compact car's file values (data/vehicles/compact_gasoline.yaml)
M, R_W, J_WHEELS, J_AXLE = 1250.0, 0.30, 3.2, 0.2
J_E, J_GB, J_CL = 0.15, 0.02, 0.02
RATIOS, FD = [3.5, 2.1, 1.4, 1.0, 0.8], 4.1
K_S = 12000.0
RHO, CD, AREA = 1.225, 0.31, 2.1


def run(*args):
    return run_ptsim(exe, env, "driveline", *args, cwd=tmp)


def run_json(*args):
    rc, out, err = run(*args, "--json")
    try:
        return rc, json.loads(out), err
    except ValueError:
        return rc, None, err


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


# ---- the keys ------------------------------------------------------------------------------
rc, j, err = run_json(CAR, "--model", "full", "--gear", "1")
if t.check(rc == 0 and j is not None, "full --json: exit 0 and JSON (%s)" % err.strip()[:200]):
    for k in ("model", "gear", "states", "natural_frequencies_hz", "damping_ratios", "mode_shapes", "frf",
              "peak_shaft_torque_nm", "overshoot_pct", "settling_time_s", "peak_jerk_mps3"):
        t.check(k in j, "JSON key %s" % k)
    t.check(j["model"] == "full" and j["gear"] == 1, "model and gear echoed")
    t.check(len(j["states"]) == 5, "full model: 5 states (3 inertias, 2 springs) (got %s)" % j["states"])
    t.check(len(j["natural_frequencies_hz"]) == 2 and len(j["damping_ratios"]) == 2 and len(j["mode_shapes"]) == 2,
            "two oscillating modes with their damping ratios and shapes")
    f = j["natural_frequencies_hz"]
    t.check(2.0 < f[0] < 10.0 and 10.0 < f[1] < 100.0,
            "a shuffle mode of 2-10 Hz and a clutch-damper mode of tens of Hz (got %s)" % f)
    for s in j["mode_shapes"]:
        vals = list(s["shape"].values())
        t.check(sorted(s["shape"]) == ["engine", "gearbox", "vehicle"], "a shape names the inertias")
        t.check(abs(max(vals, key=abs) - 1.0) < 1e-12, "a shape is normalised to 1 at its largest entry")
    for k in ("f_hz", "magnitude", "phase_deg"):
        t.check(len(j["frf"][k]) == 200, "frf.%s: 200 points by default" % k)
    t.check(all(z > 0 for z in j["damping_ratios"]), "damped modes")
    t.check(all(e["re"] < 0 for e in j["eigenvalues"]), "passive: every eigenvalue in the left half-plane")

# ---- rigid: the road-load time constant and the static gain -------------------------------------
for g in (1, 3):
    v = 50.0 / 3.6
    rc, j, err = run_json(CAR, "--model", "rigid", "--gear", str(g), "--speed-kmh", "50", "--f-min-hz", "1e-7",
                          "--f-max-hz", "1")
    if not t.check(rc == 0 and j is not None, "rigid gear %d: exit 0 (%s)" % (g, err.strip()[:200])):
        continue
    n = RATIOS[g - 1] * FD
    gamma = 1 + ((J_WHEELS + J_AXLE) + (J_E + J_GB + J_CL) * n * n) / (M * R_W * R_W)
    tau = M * gamma / (2 * 0.5 * RHO * CD * AREA * v)
    t.check(len(j["eigenvalues"]) == 1 and j["eigenvalues"][0]["im"] == 0, "rigid: one real mode")
    t.check(rel(j["eigenvalues"][0]["time_constant_s"], tau) < 1e-9,
            "rigid gear %d: time constant %.9g = m gamma / (dF/dv) %.9g" % (g, j["eigenvalues"][0]["time_constant_s"], tau))
    # |H(j w)| = n / (1 + j w tau)... at 1e-7 Hz, w tau ~ 1e-4: within 1e-8 of n
    t.check(rel(j["frf"]["magnitude"][0], n) < 1e-7, "rigid: static shaft-torque gain n (got %s, %s)" % (j["frf"]["magnitude"][0], n))
    # the shaft torque and its quasi-static value are the same law computed two ways: rounding only
    t.check(j["natural_frequencies_hz"] == [] and abs(j["overshoot_pct"]) < 1e-9, "rigid: no oscillation, no overshoot")

# ---- two inertias: the parked, undamped shaft model ---------------------------------------------
for g in (1, 2, 5):
    rc, j, err = run_json(CAR, "--model", "shaft", "--gear", str(g), "--speed-kmh", "0", "--set",
                          "driveline.shaft_damping_nms_per_rad=0")
    if not t.check(rc == 0 and j is not None, "shaft gear %d: exit 0 (%s)" % (g, err.strip()[:200])):
        continue
    n = RATIOS[g - 1] * FD
    j1 = J_E + J_GB + J_CL
    j2 = (M * R_W ** 2 + J_WHEELS + J_AXLE) / n ** 2
    k = K_S / n ** 2
    fn = math.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * math.pi)
    t.check(len(j["natural_frequencies_hz"]) == 1 and rel(j["natural_frequencies_hz"][0], fn) < 1e-9,
            "shaft gear %d: f_n %s = sqrt(k (J1 + J2) / (J1 J2)) / 2 pi %.12g" % (g, j["natural_frequencies_hz"], fn))
    t.check(abs(j["damping_ratios"][0]) < 1e-9, "undamped: zeta 0")

# ---- "done means": the modes, the Bode plot and the tip-in response ---------------------------------
out = os.path.join(tmp, "dl")
rc, text, err = run(CAR, "--model", "full", "--gear", "1", "--out", out)
if t.check(rc == 0, "full --out: exit 0 (%s)" % err.strip()[:200]):
    for f in ("summary.json", "modes.csv", "mode_shapes.svg", "mode_shapes.png", "frf.csv", "bode.svg", "bode.png",
              "tip_in.csv", "tip_in.svg", "tip_in.png"):
        t.check(os.path.isfile(os.path.join(out, f)) and os.path.getsize(os.path.join(out, f)) > 0, "--out wrote %s" % f)
    t.check("Hz" in text and "tip-in" in text and "peak shaft torque" in text, "text: modes and tip-in figures")
    with open(os.path.join(out, "tip_in.csv")) as fh:
        rows = fh.read().splitlines()
    t.check(rows[0].startswith("time_s,shaft_torque_nm,vehicle_accel_mps2"), "tip_in.csv header")
    t.check(len(rows) == 2002, "tip_in.csv: 2001 rows over 2 s (got %d)" % (len(rows) - 1))
    with open(os.path.join(out, "frf.csv")) as fh:
        t.check(fh.readline().strip() == "f_hz,magnitude,phase_deg", "frf.csv header")

# ---- tip-in and tip-out: linear, so opposite ----------------------------------------------------------
rc1, a, _ = run_json(CAR, "--model", "full", "--tip-in-nm", "40", "--ramp-s", "0.05", "--t-end-s", "1")
rc2, b, _ = run_json(CAR, "--model", "full", "--tip-in-nm", "-40", "--ramp-s", "0.05", "--t-end-s", "1")
if t.check(rc1 == 0 and rc2 == 0 and a and b, "tip-in and tip-out run"):
    t.check(a["peak_shaft_torque_nm"] > 0 and rel(a["peak_shaft_torque_nm"], -b["peak_shaft_torque_nm"]) < 1e-9,
            "tip-out mirrors tip-in (%s, %s)" % (a["peak_shaft_torque_nm"], b["peak_shaft_torque_nm"]))
    t.check(abs(a["overshoot_pct"] - b["overshoot_pct"]) < 1e-6, "the same overshoot")
    t.check(a["peak_jerk_mps3"] > 0, "a jerk")

# ---- backlash on the mechanics engine ------------------------------------------------------------------
rc1, a, _ = run_json(CAR, "--model", "shaft", "--ramp-s", "0.02", "--t-end-s", "1")
rc2, b, err = run_json(CAR, "--model", "shaft", "--ramp-s", "0.02", "--t-end-s", "1", "--backlash-rad", "0.05")
if t.check(rc1 == 0 and rc2 == 0 and a and b, "backlash runs (%s)" % err.strip()[:200]):
    t.check(b["peak_shaft_torque_nm"] > a["peak_shaft_torque_nm"],
            "the gap's closing hits harder (%s > %s)" % (b["peak_shaft_torque_nm"], a["peak_shaft_torque_nm"]))
    t.check(b["backlash_rad"] == 0.05, "backlash echoed")

# ---- the tyre option adds the wheels' inertia and the slip resistance ---------------------------------
rc, j, err = run_json(CAR, "--model", "full", "--tyre", "--speed-kmh", "40")
if t.check(rc == 0 and j is not None, "--tyre: exit 0 (%s)" % err.strip()[:200]):
    t.check([i["name"] for i in j["inertias"]] == ["engine", "gearbox", "wheels", "vehicle"], "--tyre: four inertias")
    t.check(len(j["states"]) == 6, "--tyre: 6 states")

# ---- bad input: one line, nothing on stdout, exit 2 ------------------------------------------------------
cases = [
    (["--model", "stiff"], "ptsim driveline: --model: unknown model 'stiff'"),
    (["--gear", "6"], "ptsim driveline: --gear: out of range (got 6, expected 1 to 5)"),
    (["--frf", "throttle:shaft_torque"], "ptsim driveline: --frf: unknown input 'throttle'"),
    (["--frf", "engine_torque:wheel_speed"], "ptsim driveline: --frf: unknown output 'wheel_speed'"),
    (["--model", "full", "--set", "driveline.clutch_stiffness_nm_per_rad=0"],
     "--set:1:39: driveline.clutch_stiffness_nm_per_rad: the clutch and full models need"),
    (["--tyre", "--speed-kmh", "0"], "ptsim driveline: --speed-kmh: --tyre needs a moving vehicle"),
    (["--model", "rigid", "--backlash-rad", "0.01"], "ptsim driveline: --backlash-rad: the backlash sits in the drive shaft"),
]
for args, msg in cases:
    d = os.path.join(tmp, "bad")
    rc, o, e = run(CAR, *args, "--out", d)
    lines = e.strip().splitlines()
    t.check(rc == 2 and o == "" and len(lines) == 1 and lines[0].startswith(msg) and not os.path.exists(d),
            "%s: exit 2, one line '%s' (got %d, %r)" % (" ".join(args), msg, rc, e.strip()[:200]))
bev = os.path.join(src, "data", "vehicles", "bev_compact.yaml")
rc, o, e = run(bev)
t.check(rc == 2 and "transmission.gear_ratios: the driveline models need an engine and a geared transmission" in e,
        "a BEV: exit 2 naming the missing gearbox (%r)" % e.strip()[:200])

sys.exit(t.summary())
