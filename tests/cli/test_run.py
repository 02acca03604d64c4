#!/usr/bin/env python3
"""CLI tests of `ptsim run`: exit codes, --json keys, --out files, bad input messages, the
shift comparison, the label, and the golden outputs of the shipped vehicles over the main
cycles (tests/golden/run_golden.json, compared within the tolerance stated there).

usage: test_run.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)
"""
import json, math, os, subprocess, sys, tempfile

exe = sys.argv[1]
src = os.environ.get("PTSIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
veh = lambda name: os.path.join(src, "data", "vehicles", name)
passed = failed = 0

# Under LeakSanitizer, fontconfig (loaded by PLplot's cairo driver for --out plots) keeps its
# caches until exit; suppress exactly that library so leaks of ptsim itself still fail the test.
_supp = tempfile.NamedTemporaryFile("w", suffix=".supp", delete=False)
_supp.write("leak:libfontconfig\n")
_supp.close()
env = dict(os.environ)
env["LSAN_OPTIONS"] = (env["LSAN_OPTIONS"] + ":" if env.get("LSAN_OPTIONS") else "") + "suppressions=" + _supp.name


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


def run(args, cwd=None):
    p = subprocess.run([exe] + args, capture_output=True, text=True, timeout=300, cwd=cwd, env=env)
    return p.returncode, p.stdout, p.stderr


def run_json(args):
    rc, out, err = run(args + ["--json"])
    try:
        return rc, json.loads(out), err
    except ValueError:
        return rc, None, err


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


KEYS = ["distance_km", "duration_s", "fuel_kg", "fuel_l", "fuel_l_per_100km", "co2_g_per_km", "mpgge",
        "battery_kwh_per_km", "battery_kwh_per_mi", "wall_kwh_per_100km", "trace_miss_max_mps", "trace_miss_steps"]
ENERGY = ["aero_j", "rolling_j", "grade_j", "braking_j", "driveline_loss_j", "engine_loss_j", "motor_loss_j",
          "battery_loss_j", "accessory_j"]

# ---- conventional, both methods: keys, audit, units --------------------------------------
for method in ("backward", "forward"):
    rc, d, err = run_json(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--method", method])
    check(f"run {method} exit 0", rc == 0, err)
    if d:
        for k in KEYS + ["mpg_us"]:
            check(f"{method} key {k}", finite(d.get(k)), str(d.get(k)))
        check(f"{method} soc keys present", "soc_start" in d and "soc_end" in d)
        e = d.get("energy", {})
        for k in ENERGY:
            check(f"{method} energy.{k}", finite(e.get(k)), str(e.get(k)))
        sinks = sum(e[k] for k in ENERGY) + e["kinetic_j"]
        # energy audit: in = sum of sinks to rounding (1e-9 of the input)
        check(f"{method} audit closes", abs(e["fuel_j"] + e["battery_j"] - sinks) <= 1e-9 * e["fuel_j"],
              f"{e['fuel_j']} vs {sinks}")
        # unit conversions at the edge: L/100km x mpg = 235.2146 (MODELS.md 5.3)
        check(f"{method} L/100km x mpg", abs(d["fuel_l_per_100km"] * d["mpg_us"] - 235.2146) < 1e-3,
              str(d["fuel_l_per_100km"] * d["mpg_us"]))
        # CO2 23.7 g/km per L/100 km for gasoline (MODELS.md 5.3)
        check(f"{method} co2", abs(d["co2_g_per_km"] - 23.7 * d["fuel_l_per_100km"]) < 1e-6 * d["co2_g_per_km"])
        # UDDS is 11.99 km by its trace (MODELS.md 5.2) and 1369 s
        check(f"{method} distance", abs(d["distance_km"] - 11.99) < 0.01, str(d["distance_km"]))
        check(f"{method} duration", d["duration_s"] == 1369)
        check(f"{method} follows udds", d["trace_miss_steps"] == 0)

# ---- text output ----------------------------------------------------------------------
rc, out, err = run(["run", veh("diesel_car.yaml"), "--cycle", "nedc"])
check("text run exit 0", rc == 0, err)
check("text mentions L/100km", "L/100km" in out, out[:200])

# ---- BEV ------------------------------------------------------------------------------
rc, d, err = run_json(["run", veh("bev_compact.yaml"), "--cycle", "udds"])
check("bev exit 0", rc == 0, err)
if d:
    for k in KEYS + ["soc_start", "soc_end", "range_km"]:
        check(f"bev key {k}", finite(d.get(k)), str(d.get(k)))
    check("bev no fuel", d["fuel_kg"] == 0)
    check("bev soc falls", d["soc_end"] < d["soc_start"])
    # kWh per mile = kWh per km x 1.609344 (exact mile)
    check("bev per mile", abs(d["battery_kwh_per_mi"] - 1.609344 * d["battery_kwh_per_km"]) < 1e-12)
    # wall = battery / charger efficiency 0.9 (the file's value)
    check("bev wall", abs(d["wall_kwh_per_100km"] - 100 * d["battery_kwh_per_km"] / 0.9) < 1e-9)
    # MPGe: 33.7 kWh per gallon at the wall (EPA convention)
    mi_per_kwh = 1.0 / (d["wall_kwh_per_100km"] / 100 * 1.609344)
    check("bev mpgge", abs(d["mpgge"] - 33.7 * mi_per_kwh) < 1e-6 * d["mpgge"], f"{d['mpgge']} {33.7 * mi_per_kwh}")
    e = d["energy"]
    sinks = sum(e[k] for k in ENERGY) + e["kinetic_j"]
    check("bev audit closes", abs(e["battery_j"] - sinks) <= 1e-9 * e["battery_j"])

# ---- --out: CSV and plots ------------------------------------------------------------
with tempfile.TemporaryDirectory() as tmp:
    o = os.path.join(tmp, "o")
    rc, out, err = run(["run", veh("compact_gasoline.yaml"), "--cycle", "wltc3b", "--out", o])
    check("--out exit 0", rc == 0, err)
    for f in ["run.csv"] + [f"{p}.{x}" for p in ("run_speed", "run_bsfc_map", "run_energy") for x in ("svg", "png")]:
        check(f"--out wrote {f}", os.path.isfile(os.path.join(o, f)) and os.path.getsize(os.path.join(o, f)) > 0)
    if os.path.isfile(os.path.join(o, "run.csv")):
        lines = open(os.path.join(o, "run.csv")).read().splitlines()
        head = lines[0].split(",")
        for col in ("time_s", "speed_target_mps", "speed_mps", "gear", "engine_speed_rpm", "engine_torque_nm",
                    "fuel_rate_gps", "motor_power_w", "battery_power_w", "soc"):
            check(f"csv column {col}", col in head)
        check("csv one row per sample", len(lines) == 1801 + 1, str(len(lines)))  # wltc3b: 0..1800 s
    o2 = os.path.join(tmp, "bev")
    rc, out, err = run(["run", veh("bev_compact.yaml"), "--cycle", "us06", "--out", o2, "--method", "forward"])
    check("bev --out exit 0", rc == 0, err)
    check("bev --out speed plot", os.path.isfile(os.path.join(o2, "run_speed.svg")))
    check("bev --out motor map plot", os.path.isfile(os.path.join(o2, "run_motor_map.png")))
    check("bev --out no bsfc map", not os.path.exists(os.path.join(o2, "run_bsfc_map.svg")))

# ---- shift strategies and the comparison ---------------------------------------------
rc, d, err = run_json(["run", veh("compact_gasoline.yaml"), "--cycle", "wltc3b", "--shift", "compare"])
check("compare exit 0", rc == 0, err)
if d:
    names = [s["strategy"] for s in d.get("strategies", [])]
    check("compare lists all", names == ["speed", "engine_speed", "load", "economy", "efcc", "agc"], str(names))
    fuel = {s["strategy"]: s["fuel_l_per_100km"] for s in d["strategies"]}
    # MODELS.md 5.4: economy-minded choice burns less than the fixed engine-speed schedule
    check("economy beats engine_speed", fuel["economy"] < fuel["engine_speed"], str(fuel))
for strat in ("speed", "engine_speed", "load", "economy", "efcc", "agc"):
    rc, d, err = run_json(["run", veh("compact_gasoline.yaml"), "--cycle", "hwfet", "--shift", strat])
    check(f"--shift {strat}", rc == 0 and d and d["shift"] == strat, err)

# ---- label ----------------------------------------------------------------------------
rc, d, err = run_json(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--label"])
check("label exit 0", rc == 0, err)
if d:
    for k in ("label_city", "label_highway", "label_combined"):
        check(f"label {k}", finite(d.get(k, {}).get("unadjusted")) and finite(d[k].get("adjusted")))
    # the city label is the UDDS run itself; adjusted figures are lower
    check("label city = udds", abs(d["label_city"]["unadjusted"] - d["mpg_us"]) < 1e-9)
    check("label adjusted lower", d["label_combined"]["adjusted"] < d["label_combined"]["unadjusted"])

# ---- constant-speed consumption per gear -------------------------------------------------
rc, d, err = run_json(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--constant-speed"])
check("constant-speed exit 0", rc == 0, err)
if d:
    rows = {r["speed_kmh"]: r["l_per_100km"] for r in d.get("constant_speed", [])}
    check("constant-speed rows", sorted(rows) == list(range(20, 161, 10)), str(sorted(rows)))
    # 5 gears; at 150 km/h first gear over-speeds the engine (null), top gear is feasible
    check("constant-speed 150 first gear null", rows.get(150, [0])[0] is None)
    check("constant-speed 150 top gear", finite(rows.get(150, [None] * 5)[4]))
    # at 90 km/h the higher gear burns less (lower engine speed, higher torque: MODELS.md 5.4)
    r90 = rows.get(90, [None] * 5)
    check("constant-speed 90 km/h gear 5 < gear 4", finite(r90[3]) and finite(r90[4]) and r90[4] < r90[3], str(r90))

# ---- options that change the physics in a known direction -----------------------------
def fuel(extra):
    rc, d, err = run_json(["run", veh("compact_gasoline.yaml"), "--cycle", "udds"] + extra)
    return d["fuel_kg"] if rc == 0 and d else float("nan")
base = fuel([])
check("start-stop saves fuel", fuel(["--start-stop"]) < base)
check("no cut-off costs fuel", fuel(["--no-fuel-cutoff"]) > base)
check("heavier costs fuel", fuel(["--set", "vehicle.mass_kg=1600"]) > base)
w = fuel(["--fuel-model", "willans"])
check("willans runs", finite(w) and w > 0)
# Prius as a conventional CVT car
rc, d, err = run_json(["run", veh("prius_hybrid.yaml"), "--cycle", "udds", "--set", "hybrid.architecture=conventional"])
check("prius conventional cvt", rc == 0 and d and d["fuel_kg"] > 0, err)

# ---- bad input: one clear line, exit 2 -------------------------------------------------
def bad(args, want):
    rc, out, err = run(args)
    check(f"bad {' '.join(args[2:])} exit 2", rc == 2, f"rc={rc} {err}")
    check(f"bad {' '.join(args[2:])} message", want in err and err.count("\n") <= 1, err)
    check(f"bad {' '.join(args[2:])} no stdout", out == "")

bad(["run", veh("compact_gasoline.yaml")], "--cycle is required")
bad(["run", veh("compact_gasoline.yaml"), "--cycle", "nosuchcycle"], "nosuchcycle")
bad(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--method", "sideways"], "unknown method")
bad(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--shift", "fast"], "unknown strategy")
bad(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--model", "magic"], "unknown model")
bad(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--torque-reserve", "1.5"], "torque-reserve")
bad(["run", veh("prius_hybrid.yaml"), "--cycle", "udds", "--controller", "mpc"], "--controller")
bad(["run", veh("bev_compact.yaml"), "--cycle", "udds", "--set", "battery.max_current_a=-5"], "battery.max_current_a")
# a tight current limit is a limit, not an error: the BEV misses the trace a little on UDDS
rc, d, err = run_json(["run", veh("bev_compact.yaml"), "--cycle", "udds", "--set", "battery.max_current_a=100"])
check("current limit runs", rc == 0 and d and d["trace_miss_max_mps"] > 0, err)
with tempfile.TemporaryDirectory() as tmp:
    car = os.path.join(tmp, "car.yaml")
    open(car, "w").write(
        "vehicle: {mass_kg: 1400, frontal_area_m2: 2.2, drag_coefficient: 0.3}\n"
        "tyres: {rolling_radius_m: 0.31}\n"
        "engine:\n  full_load_torque: {speed_rpm: [1000, 3000, 6000], torque_nm: [110, 170, 145]}\n"
        "transmission: {gear_ratios: [3.6, 2.1, 1.4, 1.03, 0.81], final_drive_ratio: 4.06}\n")
    # no fuel map for the map-based model: exit 2 naming the key, with file and line
    rc, out, err = run(["run", car, "--cycle", "udds", "--method", "backward", "--json"])
    check("no map exit 2", rc == 2, err)
    check("no map names the key", "engine.fuel_map_file" in err and car in err, err)
    check("no map: nothing on stdout", out == "")
    # ... the Willans model needs none
    rc, d, err = run_json(["run", car, "--cycle", "udds", "--fuel-model", "willans"])
    check("no map willans ok", rc == 0 and d and d["fuel_kg"] > 0, err)
    # a cycle the car cannot follow is a result, not an error
    cyc = os.path.join(tmp, "hard.csv")
    open(cyc, "w").write("time_s,speed_kmh\n0,0\n1,40\n2,80\n3,120\n30,120\n60,0\n")
    rc, d, err = run_json(["run", veh("compact_gasoline.yaml"), "--cycle", cyc])
    check("hard cycle exit 0", rc == 0, err)
    check("hard cycle misses reported", d and d["trace_miss_steps"] > 0 and d["trace_miss_max_mps"] > 5, str(d and d["trace_miss_steps"]))
    # --out to a place that cannot be written: exit 1, no partial files
    rc, out, err = run(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--out", "/proc/nope"])
    check("unwritable --out exit 1", rc == 1, f"rc={rc} {err}")
rc, out, err = run(["run", veh("compact_gasoline.yaml"), "--cycle", "udds", "--model", "fastsim"])
check("--model fastsim exits 0 or 2", rc in (0, 2), err)
rc, out, err = run(["run", "--help"])
check("help exit 0", rc == 0 and "--cycle" in out)

# ---- golden outputs --------------------------------------------------------------------
gold_path = os.path.join(src, "tests", "golden", "run_golden.json")
gold = json.load(open(gold_path))
rel = gold["tolerance_rel"]
for case in gold["cases"]:
    args = ["run", veh(case["vehicle"]), "--cycle", case["cycle"], "--method", case["method"]] + case.get("args", [])
    rc, d, err = run_json(args)
    name = f"golden {case['vehicle']} {case['cycle']} {case['method']} {' '.join(case.get('args', []))}"
    check(name + " exit 0", rc == 0, err)
    if not d:
        continue
    for k, want in case["expect"].items():
        got = d["energy"][k[7:]] if k.startswith("energy.") else d[k]
        ok = abs(got - want) <= rel * max(abs(want), gold["tolerance_abs"])
        check(f"{name} {k}", ok, f"got {got}, golden {want}")
    # plausibility ranges from published figures (stated in the golden file)
    lo, hi = case.get("plausible", [None, None])
    if lo is not None:
        key = case["plausible_key"]
        check(f"{name} plausible {key}", lo <= d[key] <= hi, f"{d[key]} not in [{lo}, {hi}]")

os.unlink(_supp.name)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
