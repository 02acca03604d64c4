#!/usr/bin/env python3
"""FASTSim interop through the real binary: `ptsim import fastsim` -> `ptsim check` -> the fastsim
model (`ptsim fastsim run`, and `ptsim run --model fastsim` when that command has it), the label,
the fleet batch, --out files, exit codes and the one-line error messages for bad input.

Reference values: FASTSim's own results in data/vehicles/fastsim (master_benchmark_vars.csv:
mpgge of vehicle 1 on udds; res_excel.json: the Corolla's label). The issue's tolerance is 1 %;
the JSON carries full precision, so 1e-9 relative is asserted where the port is exact
(tests/unit/test_fastsim_agreement.c checks every vehicle)."""
import csv, json, os, re, subprocess, sys, tempfile

ptsim = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DB = os.path.join(src, "data", "vehicles", "fastsim", "FASTSim_py_veh_db.csv")
DB2 = os.path.join(src, "data", "vehicles", "fastsim", "fastsim-2", "FASTSim_py_veh_db.csv")
BENCH = os.path.join(src, "data", "vehicles", "fastsim", "fastsim-1", "master_benchmark_vars.csv")
EXCEL = os.path.join(src, "data", "vehicles", "fastsim", "res_excel.json")
passed = failed = 0
# one line: "FILE:LINE:COL: field: what" (or "FILE: what" for a file that cannot be read, "ptsim: ...")
MSG = re.compile(r"^(ptsim: .+|[^:\n]+:\d+:\d+: .+|[^:\n]+: cannot .+)$")


def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


# Under LeakSanitizer, fontconfig (loaded by PLplot's cairo driver for --out plots) keeps its caches
# until exit; suppress exactly that library so leaks of ptsim itself still fail the test.
_supp = tempfile.NamedTemporaryFile("w", suffix=".supp", delete=False)
_supp.write("leak:libfontconfig\n")
_supp.close()
env = dict(os.environ)
env["LSAN_OPTIONS"] = (env["LSAN_OPTIONS"] + ":" if env.get("LSAN_OPTIONS") else "") + "suppressions=" + _supp.name


def run(*args):
    return subprocess.run([ptsim, *args], capture_output=True, text=True, env=env, timeout=600)


def one_line_error(r):
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    return len(lines) == 1 and MSG.match(lines[0]) is not None


def rel(a, b):
    return abs(a / b - 1.0) if b else abs(a)


bench = {(row["vnum"], row["cycle"]): row for row in csv.DictReader(open(BENCH))}
excel = json.load(open(EXCEL))

with tempfile.TemporaryDirectory() as tmp:
    corolla = os.path.join(tmp, "corolla.yaml")
    r = run("import", "fastsim", DB, "--id", "1", "-o", corolla, "--json")
    check("import exit 0", r.returncode == 0, r.stderr)
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    check("import json", j.get("powertrain") == "conv" and j.get("simulated") is True and j.get("file") == corolla, r.stdout)
    # FASTSim's roll-up, worked by hand (vehicle.py set_veh_mass)
    m = 136 + 1045.636 + 114 * 1.4 + (98 / 2.13 + 61) * 1.4 + (441 / 9.89) * 1.4
    check("import mass roll-up", rel(j.get("mass_kg", 0), m) < 1e-12, str(j.get("mass_kg")))
    r = run("check", corolla)
    check("imported file passes check", r.returncode == 0, r.stderr)
    text = open(corolla).read()
    check("file has a fastsim section", "\nfastsim:\n" in text and "fc_max_kw: 98" in text)

    r = run("fastsim", "run", corolla, "--cycle", "udds", "--json")
    check("fastsim run exit 0", r.returncode == 0, r.stderr)
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    keys = ["distance_km", "duration_s", "fuel_kg", "fuel_l", "fuel_l_per_100km", "co2_g_per_km", "mpg_us", "mpgge",
            "battery_kwh_per_km", "battery_kwh_per_mi", "wall_kwh_per_100km", "soc_start", "soc_end",
            "trace_miss_max_mps", "trace_miss_steps", "energy"]
    for k in keys:
        check("run json key " + k, k in j)
    for k in ["aero_j", "rolling_j", "grade_j", "braking_j", "driveline_loss_j", "engine_loss_j", "motor_loss_j",
              "battery_loss_j", "accessory_j"]:
        check("energy key " + k, k in j.get("energy", {}))
    ref = float(bench[("1", "udds")]["mpgge"])
    check("udds mpgge = FASTSim's (vehicle 1)", rel(j.get("mpgge", 0), ref) < 1e-9, f"{j.get('mpgge')} vs {ref}")
    check("energy audit closes", abs(j.get("energy", {}).get("audit_error", 1)) < 1e-9)
    check("udds distance", abs(j.get("distance_km", 0) - 7.452102665459927 * 1.609) < 1e-6)
    check("conventional has no SOC", j.get("soc_start", 0) is None)

    # the label (FASTSim Excel, res_excel.json)
    r = run("fastsim", "run", corolla, "--cycle", "hwfet", "--label", "--json")
    check("label exit 0", r.returncode == 0, r.stderr)
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    ex = excel["2016 TOYOTA Corolla 4cyl 2WD"]
    for key, xk in [("label_city", "Udds"), ("label_highway", "Hwy"), ("label_combined", "Comb")]:
        e = j.get(key, {})
        check(key + " unadjusted", rel(e.get("unadjusted", 0), ex["lab" + xk + "Mpgge"]) < 1e-6, str(e))
        check(key + " adjusted", rel(e.get("adjusted", 0), ex["adj" + xk + "Mpgge"]) < 1e-6, str(e))

    # --out: CSV and plots
    out = os.path.join(tmp, "out")
    r = run("fastsim", "run", corolla, "--cycle", "us06", "--out", out)
    check("--out exit 0", r.returncode == 0, r.stderr)
    for f in ["fastsim_timeseries.csv", "fastsim_speed.svg", "fastsim_speed.png", "fastsim_power.svg", "fastsim_power.png"]:
        check("--out wrote " + f, os.path.isfile(os.path.join(out, f)))
    rows = list(csv.DictReader(open(os.path.join(out, "fastsim_timeseries.csv")))) if os.path.isfile(os.path.join(out, "fastsim_timeseries.csv")) else []
    check("time series has every step", len(rows) == 600, str(len(rows)))

    # --set reaches the model: more mass, less mpgge
    r = run("fastsim", "run", corolla, "--cycle", "udds", "--json", "--set", "vehicle.mass_kg=2000")
    check("--set mass lowers mpgge", r.returncode == 0 and json.loads(r.stdout)["mpgge"] < ref, r.stderr)

    # BEV: import -> check -> run
    leaf = os.path.join(tmp, "leaf.yaml")
    r = run("import", "fastsim", DB2, "--id", "19", "-o", leaf)   # the fastsim-2 (snake_case) file
    check("import BEV from the snake_case file", r.returncode == 0, r.stderr)
    check("BEV passes check", run("check", leaf).returncode == 0)
    r = run("fastsim", "run", leaf, "--cycle", "udds", "--json", "--label")
    check("BEV run exit 0", r.returncode == 0, r.stderr)
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    ex = excel["2016 Leaf 24 kWh"]
    check("BEV lab udds kWh/mi = FASTSim Excel", rel(j.get("battery_kwh_per_mi", 0), ex["labUddsKwhPerMile"]) < 1e-6,
          str(j.get("battery_kwh_per_mi")))
    check("BEV adjusted combined kWh/mi", rel(j.get("label_combined", {}).get("adjusted", 0), ex["adjCombKwhPerMile"]) < 1e-6)
    check("BEV SOC falls", j.get("soc_end", 1) < j.get("soc_start", 0))
    check("BEV wall energy above battery energy", j.get("wall_kwh_per_100km", 0) > 100 * j.get("battery_kwh_per_km", 1))

    # ptsim run --model fastsim (the run command's dispatch), when the build has it
    r = run("run", corolla, "--cycle", "udds", "--model", "fastsim", "--json")
    if r.returncode == 0:
        check("run --model fastsim = fastsim run", rel(json.loads(r.stdout)["mpgge"], ref) < 1e-12)
    else:
        check("run --model fastsim available", False, r.stderr)

    # hybrids: imported and simulated, charge-balanced as FASTSim does (mpgge as master_benchmark_vars.csv)
    hev = os.path.join(tmp, "cmax.yaml")
    r = run("import", "fastsim", DB, "--id", "9", "-o", hev)
    check("import HEV exit 0", r.returncode == 0, r.stderr)
    check("import HEV has no note", "not yet simulated" not in r.stderr, r.stderr)
    check("HEV file passes check", run("check", hev).returncode == 0)
    r = run("fastsim", "run", hev, "--cycle", "udds", "--json")
    check("HEV run exit 0", r.returncode == 0, r.stderr)
    jh = json.loads(r.stdout) if r.returncode == 0 else {}
    check("HEV powertrain", jh.get("powertrain") == "hev", str(jh.get("powertrain")))
    # 1e-9: the unit agreement test finds ~3e-16; the margin is for the JSON round trip
    check("HEV udds mpgge = FASTSim's", rel(jh.get("mpgge", 0), float(bench[("9", "udds")]["mpgge"])) < 1e-9,
          str(jh.get("mpgge")))
    check("HEV charge balance ran", jh.get("charge_balance_runs", 0) >= 1, str(jh.get("charge_balance_runs")))
    check("HEV SOC-corrected fuel given", jh.get("soc_corrected_fuel_l_per_100km", 0) > 0)
    r = run("fastsim", "run", hev, "--cycle", "udds")
    check("HEV text names the SOC-corrected fuel", r.returncode == 0 and "SOC-corrected fuel" in r.stdout, r.stdout)

    # list
    r = run("import", "fastsim", DB, "--list", "--json")
    check("list", r.returncode == 0 and len(json.loads(r.stdout)["vehicles"]) == 68, r.stderr)

    # bad input: exit 2, one line
    for name, args in [
        ("unknown id", ["import", "fastsim", DB, "--id", "999", "-o", os.path.join(tmp, "x.yaml")]),
        ("missing id", ["import", "fastsim", DB]),
        ("missing database", ["import", "fastsim", os.path.join(tmp, "nope.csv"), "--id", "1"]),
        ("not a database", ["import", "fastsim", os.path.join(src, "data", "cycles", "udds.csv"), "--id", "1"]),
        ("unknown format", ["import", "advisor", DB]),
        ("unknown cycle", ["fastsim", "run", corolla, "--cycle", "nosuchcycle"]),
        ("no cycle", ["fastsim", "run", corolla]),
        ("bad --set", ["fastsim", "run", corolla, "--cycle", "udds", "--set", "fastsim.fc_max_kw=-5"]),
        ("bad jobs", ["fastsim", "batch", DB, "--jobs", "0"]),
    ]:
        r = run(*args)
        check(name + ": exit 2", r.returncode == 2, f"{r.returncode} {r.stderr}")
        check(name + ": one-line message", one_line_error(r), r.stderr)
    check("not-a-database message names the column",
          "vehPtType" in run("import", "fastsim", os.path.join(src, "data", "cycles", "udds.csv"), "--id", "1").stderr
          or "column missing" in run("import", "fastsim", os.path.join(src, "data", "cycles", "udds.csv"), "--id", "1").stderr)
    bad = os.path.join(tmp, "bad.csv")
    lines = open(DB, newline="").read().split("\r\n")
    lines[1] = lines[1].replace("Conv,0.3,", "Conv,zero,", 1)
    open(bad, "w", newline="").write("\r\n".join(lines))
    r = run("import", "fastsim", bad, "--id", "1")
    check("bad cell: exit 2", r.returncode == 2, r.stderr)
    check("bad cell: FILE:LINE:COL: column", re.match(r"^.*bad\.csv:2:5: dragCoef: not a number", r.stderr) is not None, r.stderr)
    check("bad --set names the key", "fastsim.fc_max_kw" in run("fastsim", "run", corolla, "--cycle", "udds", "--set",
                                                                 "fastsim.fc_max_kw=-5").stderr)

    # the fleet batch on 2 threads: every Conv and BEV row x 3 cycles, same figures as single runs
    r = run("fastsim", "batch", DB, "--jobs", "2", "--json", "--out", out)
    check("batch exit 0", r.returncode == 0, r.stderr[-500:])
    j = json.loads(r.stdout) if r.returncode == 0 else {}
    check("batch runs", j.get("runs") == 3 * 68 and j.get("simulated") == 68, str(j.get("runs")))
    check("batch skips nothing", len(j.get("skipped", [])) == 0, str(j.get("skipped")))
    res = {(e["id"], e["cycle"]): e for e in j.get("results", [])}
    check("batch = single run (vehicle 1 udds)", rel(res.get((1, "udds"), {}).get("mpgge", 0), ref) < 1e-12)
    for (vid, cyc), row in bench.items():
        e = res.get((int(vid), cyc))
        if e and e["powertrain"] != "bev" and float(row["mpgge"]) > 0:
            check(f"batch vehicle {vid} {cyc} within 0.1 % of FASTSim", rel(e["mpgge"], float(row["mpgge"])) < 1e-3)
    check("batch csv", os.path.isfile(os.path.join(out, "fastsim_batch.csv")))
    r1 = run("fastsim", "batch", DB, "--jobs", "1", "--json")
    j1 = json.loads(r1.stdout) if r1.returncode == 0 else {}
    check("batch: 1 and 2 threads agree", [e["mpgge"] for e in j1.get("results", [])] == [e["mpgge"] for e in j.get("results", [])])

os.unlink(_supp.name)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
