#!/usr/bin/env python3
"""`ptsim perf`, `ptsim roadload`, `ptsim coastdown` on the real binary: every shipped vehicle with
every command, the JSON keys of the issue, outputs written with --out, independent checks of a
few numbers (road load by hand, the CPP closed form t = m v^2 / (2P) with no resistance, the
coast-down fit of a curve made here from known A, B, C), and clear messages with exit code 2
for bad input."""
import json, math, os, shutil, subprocess, sys, tempfile

ptsim = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
veh_dir = os.path.join(src, "data", "vehicles")
passed = failed = 0


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


# Under the sanitizer build, LeakSanitizer reports allocations that fontconfig/cairo/PLplot keep
# for the process lifetime when a plot is drawn; those are third-party, not ptsim's leaks. Use the
# project's suppression file (tests/lsan.supp) unless LSAN_OPTIONS already names one.
_env = dict(os.environ)
_supp_dir = None
if "suppressions=" not in _env.get("LSAN_OPTIONS", ""):
    _supp = os.path.join(src, "tests", "lsan.supp")
    if not os.path.exists(_supp):
        _supp_dir = tempfile.mkdtemp(prefix="ptsim-lsan-")
        _supp = os.path.join(_supp_dir, "lsan.supp")
        open(_supp, "w").write("".join(f"leak:{lib}\n" for lib in
                                       ["libfontconfig", "libcairo", "libpango", "libplplot", "libglib"]))
    _env["LSAN_OPTIONS"] = (_env.get("LSAN_OPTIONS", "") + ":suppressions=" + _supp).lstrip(":")


def run(*args):
    p = subprocess.run([ptsim, *args], capture_output=True, text=True, timeout=300, env=_env)
    return p.returncode, p.stdout, p.stderr


def run_json(name, *args):
    rc, out, err = run(*args, "--json")
    check(name + ": exit 0", rc == 0, err.strip()[-300:])
    try:
        return json.loads(out)
    except ValueError:
        check(name + ": one JSON object", False, out[:200])
        return {}


def finite(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


tmp = tempfile.mkdtemp(prefix="ptsim-perf-")
PERF_KEYS = ["t_0_100_kmh_s", "t_0_60_mph_s", "t_0_400_m_s", "t_80_120_kmh_s", "v_max_kmh", "v_max_gear",
             "gradeability_pct"]
PERF_LISTS = ["shift_speeds_kmh", "gradeability_by_gear_pct"]

# a hybrid: perf drives the envelope of its sources (wot; tests/cli/test_hybrid_size.py checks the
# figures); the idealised cpp source is refused in one line naming the key; with the engine path
# alone perf runs it as a conventional car
prius = os.path.join(veh_dir, "prius_hybrid.yaml")
rc_p, out_p, err_p = run("perf", prius, "--mode", "cpp")
rc_r, out_r, err_r = run("run", prius, "--cycle", "udds")
check("perf hybrid cpp: exit 2", rc_p == 2 and out_p == "", f"rc={rc_p} {err_p}")
check("perf hybrid cpp: one line naming the key", err_p.count("\n") == 1 and "perf.mode" in err_p, repr(err_p))
check("run drives the hybrid", rc_r == 0 and err_r == "", repr(err_r))
AS_CONV = {"prius_hybrid": ["--set", "hybrid.architecture=conventional"]}

for v in ["compact_gasoline", "diesel_car", "prius_hybrid"]:
    path = os.path.join(veh_dir, v + ".yaml")
    for mode in ["wot", "cpp", "ctp"]:
        j = run_json(f"perf {v} {mode}", "perf", path, "--mode", mode, *AS_CONV.get(v, []))
        for k in PERF_KEYS:
            check(f"perf {v} {mode}: {k} finite", finite(j.get(k)), str(j.get(k)))
        for k in PERF_LISTS:
            check(f"perf {v} {mode}: {k} list", isinstance(j.get(k), list))
        audit = j.get("energy_audit_j", {})
        if audit:
            check(f"perf {v} {mode}: audit closes", abs(audit["residual"]) <= 1e-6 * audit["engine"] + 1e-3, str(audit))
        if finite(j.get("t_0_100_kmh_s")):
            check(f"perf {v} {mode}: plausible 0-100", 3.0 < j["t_0_100_kmh_s"] < 30.0, str(j["t_0_100_kmh_s"]))
    j = run_json(f"roadload {v}", "roadload", path, "--speed-kmh", "100")
    for k in ["rolling_n", "aero_n", "grade_n", "total_n", "power_w"]:
        check(f"roadload {v}: {k}", finite(j.get(k)))
    j = run_json(f"coastdown {v}", "coastdown", path)
    check(f"coastdown {v}: time", finite(j.get("time_s")) and j["time_s"] > 30)
    fit = j.get("fit_of_simulation", {})
    check(f"coastdown {v}: self-fit A", finite(fit.get("a_n")) and abs(fit["a_n"] - j.get("a_n", 0)) <= 5e-3 * j.get("a_n", 0))

# geared cars: shifts and per-gear lists
j = run_json("perf compact", "perf", os.path.join(veh_dir, "compact_gasoline.yaml"))
check("compact: 4 shifts", len(j.get("shift_speeds_kmh", [])) == 4, str(j.get("shift_speeds_kmh")))
check("compact: 5 gradeabilities", len(j.get("gradeability_by_gear_pct", [])) == 5)
gg = j.get("gradeability_by_gear_pct", [])
check("compact: gradeability falls with gear", len(gg) == 5 and all(a > b for a, b in zip(gg, gg[1:])))
check("compact: v_max in top gear", j.get("v_max_gear") == 5)
jb = run_json("perf compact best", "perf", os.path.join(veh_dir, "compact_gasoline.yaml"), "--shift", "best",
              "--shift-time-s", "0")
jm = run_json("perf compact max", "perf", os.path.join(veh_dir, "compact_gasoline.yaml"), "--shift", "max-speed",
              "--shift-time-s", "0")
check("best shift not slower", jb.get("t_0_100_kmh_s", 1e9) <= jm.get("t_0_100_kmh_s", 0) + 1e-6)
jg = run_json("perf compact grade", "perf", os.path.join(veh_dir, "compact_gasoline.yaml"), "--grade-pct", "5")
check("a 5 % grade is slower", jg.get("t_0_100_kmh_s", 0) > j.get("t_0_100_kmh_s", 1e9))

# road load by hand: compact_gasoline, 100 km/h: c_r m g + 1/2 rho Cd A v^2
j = run_json("roadload by hand", "roadload", os.path.join(veh_dir, "compact_gasoline.yaml"), "--speed-kmh", "100")
v = 100 / 3.6
check("rolling by hand", abs(j.get("rolling_n", 0) - 0.011 * 1250 * 9.81) < 1e-6)
check("aero by hand", abs(j.get("aero_n", 0) - 0.5 * 1.225 * 0.31 * 2.1 * v * v) < 1e-6)
check("power = total v", abs(j.get("power_w", 0) - j.get("total_n", 1) * v) < 1e-6)
j = run_json("roadload grade", "roadload", os.path.join(veh_dir, "compact_gasoline.yaml"), "--speed-kmh", "50",
             "--grade-pct", "10")
check("grade force by hand", abs(j.get("grade_n", 0) - 1250 * 9.81 * math.sin(math.atan(0.1))) < 1e-6)

# CPP with no resistance: an A-B-C vehicle with zero road load and no rotating masses
car = os.path.join(tmp, "ideal.yaml")
open(car, "w").write("""name: ideal
vehicle: {mass_kg: 1000, road_load: {a_n: 0, b_n_per_mps: 0, c_n_per_mps2: 0}}
tyres: {rolling_radius_m: 0.3}
motor: {max_power_w: 50000, max_torque_nm: 200, max_speed_rpm: 12000}
transmission: {final_drive_ratio: 8, efficiency: 1}
""")
j = run_json("cpp closed form", "perf", car, "--mode", "cpp", "--power-w", "50000", "--no-rotating-masses",
             "--no-traction-limit")
check("cpp t = m v^2/(2P)", abs(j.get("t_0_100_kmh_s", 0) - 1000 * v * v / (2 * 50000)) < 1e-5 * 7.7,
      str(j.get("t_0_100_kmh_s")))
j = run_json("cpp target", "perf", car, "--mode", "cpp", "--target-0-100-s", "8", "--no-rotating-masses",
             "--no-traction-limit")
check("power for 8 s = m v^2/(2 t)", abs(j.get("power_for_target_w", 0) / (1000 * v * v / 16) - 1) < 1e-5)
j = run_json("bev wot", "perf", car)
check("bev wot runs", finite(j.get("t_0_100_kmh_s")))

# coast-down fit of data made here by RK4 from A = 120 N, B = 1.5 N/(m/s), C = 0.40 N/(m/s)^2, m = 1300 kg
A, B, C, M = 120.0, 1.5, 0.40, 1300.0
data = os.path.join(tmp, "coast.csv")
with open(data, "w") as f:
    f.write("time_s,speed_kmh\n")
    vv, t, h = 33.0, 0.0, 0.01
    acc = lambda u: -(A + B * u + C * u * u) / M
    for i in range(12001):
        if i % 50 == 0:
            f.write(f"{t:.2f},{vv * 3.6:.10f}\n")
        k1 = acc(vv); k2 = acc(vv + h / 2 * k1); k3 = acc(vv + h / 2 * k2); k4 = acc(vv + h * k3)
        vv += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4); t += h
        if vv < 2.0:
            break
j = run_json("coastdown fit", "coastdown", "--fit", data, "--mass-kg", str(M), "--out", os.path.join(tmp, "cd"))
check("fit A within 0.5 %", abs(j.get("a_n", 0) / A - 1) < 5e-3, str(j.get("a_n")))
check("fit B within 0.5 %", abs(j.get("b_n_per_mps", 0) / B - 1) < 5e-3, str(j.get("b_n_per_mps")))
check("fit C within 0.5 %", abs(j.get("c_n_per_mps2", 0) / C - 1) < 5e-3, str(j.get("c_n_per_mps2")))
check("fit residual small", j.get("rms_residual_mps", 1) < 1e-6)
check("fit plot written", os.path.exists(os.path.join(tmp, "cd", "coastdown_fit.svg")))
# the same coast-down sampled at 100 Hz (dense data takes one RK4 step per sample, the sparse
# eight): the same coefficients, to 1e-4 of each (the two fits' integration errors are ~1e-10,
# the spread of A, B, C on noise-free data smaller still)
dense = os.path.join(tmp, "coast_dense.csv")
with open(dense, "w") as f:
    f.write("time_s,speed_kmh\n")
    vv, t, h = 33.0, 0.0, 0.01
    for i in range(12001):
        f.write(f"{t:.2f},{vv * 3.6:.10f}\n")
        k1 = acc(vv); k2 = acc(vv + h / 2 * k1); k3 = acc(vv + h / 2 * k2); k4 = acc(vv + h * k3)
        vv += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4); t += h
        if vv < 2.0:
            break
jd = run_json("coastdown fit dense", "coastdown", "--fit", dense, "--mass-kg", str(M))
for key in ("a_n", "b_n_per_mps", "c_n_per_mps2"):
    check(f"dense fit {key} = sparse fit", abs(jd.get(key, 0) / j.get(key, 1) - 1) < 1e-4, f"{jd.get(key)} vs {j.get(key)}")

# outputs
out = os.path.join(tmp, "perf")
rc, _, err = run("perf", os.path.join(veh_dir, "diesel_car.yaml"), "--out", out)
check("perf --out exit 0", rc == 0, err[-200:])
for f in ["perf.csv", "perf_speed.svg", "perf_speed.png", "perf_accel.svg", "perf_engine_speed.svg",
          "traction_diagram.svg", "traction_diagram.csv", "gradeability.csv", "gradeability.svg"]:
    check("perf --out wrote " + f, os.path.exists(os.path.join(out, f)))
header = open(os.path.join(out, "perf.csv")).readline()
check("perf.csv header", header.startswith("time_s,speed_kmh,accel_mps2,distance_m,gear,engine_speed_rpm"))
out = os.path.join(tmp, "rl")
rc, _, err = run("roadload", os.path.join(veh_dir, "compact_gasoline.yaml"), "--out", out)
for f in ["roadload.csv", "roadload_forces.svg", "roadload_power.png", "traction_diagram.svg"]:
    check("roadload --out wrote " + f, os.path.exists(os.path.join(out, f)))

# pedal cycle and a grade varying with distance
pedal = os.path.join(tmp, "pedal.csv")
open(pedal, "w").write("time_s,throttle\n0,1\n10,1\n11,0\n18,0\n19,0.6\n30,0.6\n")
j = run_json("pcp", "perf", os.path.join(veh_dir, "compact_gasoline.yaml"), "--pedal", pedal)
au = j.get("energy_audit_j", {"residual": 1e9, "engine": 0})
check("pcp audit closes", abs(au["residual"]) < 1e-6 * au["engine"] + 1e-3)
check("pcp runs the history", abs(j.get("t_end_s", 0) - 30) < 1e-6)
grade = os.path.join(tmp, "grade.csv")
open(grade, "w").write("distance_m,grade_pct\n0,0\n100,0\n200,8\n2000,8\n")
j = run_json("grade file", "perf", os.path.join(veh_dir, "compact_gasoline.yaml"), "--grade-file", grade)
check("grade file: grade work", j.get("energy_audit_j", {}).get("grade", 0) > 0)

# vehicle-file forms (docs/performance.md): rolling-resistance models, part-throttle model, loss keys
compact = os.path.join(veh_dir, "compact_gasoline.yaml")
mg = 1250 * 9.81
j = run_json("roadload wong", "roadload", compact, "--speed-kmh", "100", "--set", "vehicle.rolling_resistance.model=wong")
# Wong, Theory of Ground Vehicles ch. 1: f_r = 0.01 (1 + V/160), V km/h; 1e-9 N: rounding
check("roadload reports wong", j.get("rolling_model") == "wong", str(j.get("rolling_model")))
check("wong rolling by hand", abs(j.get("rolling_n", 0) - 0.01 * (1 + 100 / 160) * mg) < 1e-9, str(j.get("rolling_n")))
PL = ["--set", "vehicle.rolling_resistance.model=power_law", "--set", "vehicle.rolling_resistance.tyre_pressure_kpa=240",
      "--set", "vehicle.rolling_resistance.alpha=-0.4", "--set", "vehicle.rolling_resistance.beta=0.85",
      "--set", "vehicle.rolling_resistance.a=0.0666", "--set", "vehicle.rolling_resistance.b_h_per_km=1.6e-5",
      "--set", "vehicle.rolling_resistance.c_h2_per_km2=5.9e-7"]
j = run_json("roadload power law", "roadload", compact, "--speed-kmh", "100", *PL)
# SAE J2452 form F = n p^alpha Z^beta (a + b V + c V^2), 4 tyres, Z = m g / 4; 1e-9 relative: rounding
pl = 4 * 240 ** -0.4 * (mg / 4) ** 0.85 * (0.0666 + 1.6e-5 * 100 + 5.9e-7 * 100 ** 2)
check("roadload reports power_law", j.get("rolling_model") == "power_law")
check("power-law rolling by hand", abs(j.get("rolling_n", 0) / pl - 1) < 1e-9, f"{j.get('rolling_n')} vs {pl}")
j = run_json("coastdown wong", "coastdown", compact, "--set", "vehicle.rolling_resistance.model=wong")
check("coastdown wong: A = 0.01 m g", abs(j.get("a_n", 0) - 0.01 * mg) < 1e-9, str(j.get("a_n")))
jp = run_json("perf power law", "perf", compact, *PL)
check("perf power law runs", finite(jp.get("t_0_100_kmh_s")))

base = run_json("perf base", "perf", compact)
check("part throttle model default mt", base.get("part_throttle_model") == "mt", str(base.get("part_throttle_model")))
ftp_mt = run_json("perf ftp mt", "perf", compact, "--throttle", "0.6", "--t-max-s", "30")
ftp_lin = run_json("perf ftp linear", "perf", compact, "--throttle", "0.6", "--t-max-s", "30", "--part-throttle", "linear")
ftp_set = run_json("perf ftp linear by key", "perf", compact, "--throttle", "0.6", "--t-max-s", "30",
                   "--set", "engine.part_throttle_model=linear")
wot30 = run_json("perf wot 30 s", "perf", compact, "--t-max-s", "30")
check("ftp linear reported", ftp_lin.get("part_throttle_model") == "linear" and ftp_set.get("part_throttle_model") == "linear")
check("ftp key = flag", ftp_set.get("distance_m") == ftp_lin.get("distance_m"))
check("ftp models differ", abs(ftp_mt.get("distance_m", 0) - ftp_lin.get("distance_m", 0)) > 1.0)
# never faster than WOT (1e-6: integration tolerance)
check("ftp mt not faster than wot", ftp_mt.get("distance_m", 1e9) <= wot30.get("distance_m", 0) * (1 + 1e-6))
full_lin = run_json("perf wot linear", "perf", compact, "--t-max-s", "30", "--part-throttle", "linear")
check("full throttle: models agree", full_lin.get("distance_m") == wot30.get("distance_m"))
pedal = os.path.join(tmp, "pedal70.csv")
open(pedal, "w").write("time_s,throttle\n0,0.7\n30,0.7\n")
jp = run_json("pcp mt", "perf", compact, "--pedal", pedal)
check("pcp mt not faster than wot", jp.get("distance_m", 1e9) <= wot30.get("distance_m", 0) * (1 + 1e-6),
      f"{jp.get('distance_m')} vs {wot30.get('distance_m')}")
check("pcp mt moves", jp.get("distance_m", 0) > 100)

jl = run_json("perf loss key", "perf", compact, "--set", "transmission.loss_torque_nm=5",
              "--set", "transmission.loss_fraction=0.05")
jf = run_json("perf loss flags", "perf", compact, "--loss-torque-nm", "5", "--loss-fraction", "0.05")
check("loss keys = loss flags", jl.get("t_0_100_kmh_s") == jf.get("t_0_100_kmh_s") and jl.get("loss_torque_nm") == 5)
check("loss model changes the run", jl.get("t_0_100_kmh_s") != base.get("t_0_100_kmh_s"))
jo = run_json("perf loss flags override", "perf", compact, "--set", "transmission.loss_torque_nm=5",
              "--set", "transmission.loss_fraction=0.05", "--loss-torque-nm", "0", "--loss-fraction", "0")
check("flags override loss keys", jo.get("t_0_100_kmh_s") == base.get("t_0_100_kmh_s") and jo.get("loss_torque_nm") == 0)


# bad input: exit 2 and one clear line
def bad(name, args, needle):
    rc, out, err = run(*args)
    check(name + ": exit 2", rc == 2, f"rc={rc} {err}")
    check(name + ": message", needle in err, err)
    check(name + ": no stdout", out == "")

compact = os.path.join(veh_dir, "compact_gasoline.yaml")
bad("unknown mode", ["perf", compact, "--mode", "fast"], "expected wot, cpp, ctp or pcp")
bad("bad shift rule", ["perf", compact, "--shift", "late"], "expected max-speed or best")
bad("negative power", ["perf", compact, "--mode", "cpp", "--power-w", "-5"], "--power-w")
bad("pcp without pedal", ["perf", compact, "--mode", "pcp"], "--pedal")
bad("missing pedal file", ["perf", compact, "--pedal", os.path.join(tmp, "none.csv")], "none.csv")
bad("pedal file without throttle", ["perf", compact, "--pedal", grade], "expected time_s and throttle")
bad("bad --set", ["perf", compact, "--set", "transmission.final_drive_ratio=-1"], "transmission.final_drive_ratio")
bad("unknown part-throttle model", ["perf", compact, "--part-throttle", "cubic"], "expected mt or linear")
bad("bad part-throttle key", ["perf", compact, "--set", "engine.part_throttle_model=cubic"], "engine.part_throttle_model")
bad("loss fraction key >= 1", ["perf", compact, "--set", "transmission.loss_fraction=1.2"], "transmission.loss_fraction")
bad("power law without a", ["roadload", compact, "--set", "vehicle.rolling_resistance.model=power_law"],
    "vehicle.rolling_resistance.a")
bad("unknown rolling model", ["roadload", compact, "--set", "vehicle.rolling_resistance.model=cubic"],
    "vehicle.rolling_resistance.model")
bad("roadload bad speed", ["roadload", compact, "--speed-kmh", "-3"], "--speed-kmh")
bad("coastdown fit without mass", ["coastdown", "--fit", data], "--mass-kg")
bad("coastdown fit with vehicle", ["coastdown", compact, "--fit", data, "--mass-kg", "1000"], "no VEHICLE")
nonmono = os.path.join(tmp, "nonmono.csv")
open(nonmono, "w").write("time_s,speed_mps\n0,30\n1,29\n1,28\n2,27\n3,26\n4,25\n")
bad("coastdown fit time not increasing", ["coastdown", "--fit", nonmono, "--mass-kg", "1000"], "times must increase")
few = os.path.join(tmp, "few.csv")
open(few, "w").write("time_s,speed_mps\n0,30\n1,29\n")
bad("coastdown fit too few points", ["coastdown", "--fit", few, "--mass-kg", "1000"], "too few points")
nospeed = os.path.join(tmp, "nospeed.csv")
open(nospeed, "w").write("time_s,velocity\n0,30\n")
bad("coastdown fit no speed column", ["coastdown", "--fit", nospeed, "--mass-kg", "1000"], "speed_mps")
bad("coastdown no vehicle", ["coastdown"], "VEHICLE")
# caps and "no answer" say so: what sets each top speed and gradeability, and a best shift speed
# only where the acceleration curves of two gears cross (null with the reason otherwise)
for v in ("compact_gasoline", "diesel_car", "bev_compact"):
    j = run_json(f"perf {v} limits", "perf", os.path.join(veh_dir, v + ".yaml"))
    check(f"perf {v}: v_max_limited_by", j.get("v_max_limited_by") in ("power", "engine_speed", "search_limit"), str(j.get("v_max_limited_by")))
    check(f"perf {v}: gradeability_limited_by", j.get("gradeability_limited_by") in ("power", "traction", "search_limit"))
    bs, notes = j.get("best_shift_speeds_kmh", []), j.get("best_shift_notes", [])
    check(f"perf {v}: one note per best shift", len(bs) == len(notes))
    check(f"perf {v}: a best shift speed or a reason, never both, never 0",
          all((b is None) != (n is None) and (b is None or b > 0) for b, n in zip(bs, notes)), f"{bs} {notes}")
    lim = j.get("v_max_limited_by_gear", [])
    check(f"perf {v}: limits per gear", len(lim) == len(j.get("v_max_by_gear_kmh", [])))
# the diesel's upper gears cross (3-4 and 4-5), its lower ones run to the rev limit
j = run_json("perf diesel best shift", "perf", os.path.join(veh_dir, "diesel_car.yaml"))
bs = j.get("best_shift_speeds_kmh", [])
check("perf diesel: crossings in the upper gears", len(bs) == 4 and bs[0] is None and bs[2] is not None and bs[3] is not None, str(bs))
# the top speed of the petrol compact ends at the rev limit: the text says so
rc, out, err = run("perf", os.path.join(veh_dir, "compact_gasoline.yaml"))
check("perf compact text: rev-limited", "(rev-limited in 5th)" in out, out[:400])
check("perf compact text: a dash, not 0.0, for no best shift", "best shift 1-2: gear 1 accelerates harder" in out)
# a top speed the search could not bound: a constant-force source on a car with almost no drag
j = run_json("perf ctp no drag", "perf", compact, "--mode", "ctp", "--torque-nm", "150",
             "--set", "vehicle.drag_coefficient=0.0001", "--set", "vehicle.rolling_resistance_coefficient=0.0001")
check("perf ctp without drag: v_max is a search bound", j.get("v_max_limited_by") == "search_limit", str(j.get("v_max_limited_by")))
# constant tractive torque runs in first gear's ratio, and its trace says gear 1
out_ctp = os.path.join(tmp, "ctp")
rc, out, err = run("perf", compact, "--mode", "ctp", "--torque-nm", "150", "--out", out_ctp)
rows = open(os.path.join(out_ctp, "perf.csv")).read().split("\n")[1:-1] if rc == 0 else []
check("perf ctp trace: gear 1", rows and all(r.split(",")[4] == "1" for r in rows), rows[:2])
rc, out, err = run("perf", "--help")
check("perf --help exit 0", rc == 0 and "--mode" in out)

shutil.rmtree(tmp, ignore_errors=True)
if _supp_dir:
    shutil.rmtree(_supp_dir, ignore_errors=True)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
