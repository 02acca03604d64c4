#!/usr/bin/env python3
"""`ptsim sweep` and `ptsim optimize` on the real binary:
- every output of a sweep row equals what `ptsim run --json` / `ptsim perf --json` print with the
  same values given as --set (the parameters reach the def through the same key table);
- the designs: a full factorial has every combination once; a Latin hypercube puts exactly one
  point in each of its n strata per parameter; Sobol points are GSL's (the first points of the
  sequence in 2-D are known: 0.5,0.5; 0.75,0.25; 0.25,0.75);
- a sweep stopped after K chunks (the PTSIM_SWEEP_STOP_AFTER hook) leaves RESULTS.partial with
  whole chunks only and resumes to exactly the rows of an uninterrupted run, with 1 or 2 threads;
- a design the model refuses is a 'failed' row with its message;
- --pareto marks the non-dominated designs (checked against a brute-force O(n^2) front here);
- optimize: a BEV's final drive minimising UDDS energy with a top-speed floor that binds (the
  constraint is active, the optimum lies on it, and no feasible point of a fine scan beats it),
  and the same without the constraint against a fine scan;
- bad input: one line FILE:LINE:COL: field: ..., exit 2, no database left."""
import json, math, os, shutil, sqlite3, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, run_ptsim, test_env

ptsim = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
env = test_env(src)
t = Tally()
check = t.check
tmp = tempfile.mkdtemp(prefix="ptsim_sweep_")
veh = os.path.join(src, "data", "vehicles", "compact_gasoline.yaml")
bev = os.path.join(src, "data", "vehicles", "bev_compact.yaml")


def run(*args, extra_env=None):
    e = dict(env)
    if extra_env:
        e.update(extra_env)
    import subprocess
    r = subprocess.run([ptsim] + list(args), capture_output=True, text=True, timeout=600, env=e)
    return r.returncode, r.stdout, r.stderr


def write(name, text):
    p = os.path.join(tmp, name)
    with open(p, "w") as f:
        f.write(text)
    return p


def rows(db, order="design, analysis"):
    c = sqlite3.connect(db)
    r = c.execute("SELECT * FROM results ORDER BY " + order).fetchall()
    c.close()
    return r


# ---- values agree with ptsim run / ptsim perf ------------------------------------------------
spec = write("small.yaml", f"""
vehicle: {veh}
parameters:
  vehicle.mass_kg: [1150, 1400]
  vehicle.drag_coefficient: {{from: 0.28, to: 0.34, steps: 2}}
  transmission.gear_ratios[4]: [0.8, 0.7]
analyses:
  - cycle: udds
  - {{cycle: hwfet, method: forward, name: hw_fwd}}
  - type: perf
outputs: [fuel_l_per_100km, co2_g_per_km, trace_miss_steps, shifts, t_0_100_kmh_s, v_max_kmh, gradeability_pct]
chunk: 3
""")
db = os.path.join(tmp, "small.sqlite")
rc, out, err = run("sweep", spec, "--out", db, "--json")
check(rc == 0, "sweep runs: " + err)
info = json.loads(out) if rc == 0 else {}
check(info.get("designs") == 8 and info.get("chunks") == 3, "8 designs in 3 chunks: %s" % out)
check(not os.path.exists(db + ".partial"), "a finished sweep leaves no .partial file")
con = sqlite3.connect(db)
cols = [d[1] for d in con.execute("PRAGMA table_info(results)")]
check(cols[:5] == ["design", "analysis", "vehicle.mass_kg", "vehicle.drag_coefficient", "transmission.gear_ratios[4]"],
      "results columns: %s" % cols)
stored = con.execute("SELECT text FROM spec").fetchone()[0]
check(stored == open(spec).read(), "the spec text is stored beside the results")
res = con.execute("SELECT * FROM results ORDER BY design, analysis").fetchall()
con.close()
check(len(res) == 24, "one row per design and analysis: %d" % len(res))
combos = sorted({(r[2], r[3], r[4]) for r in res})
check(combos == sorted((m, c, g) for m in (1150.0, 1400.0) for c in (0.28, 0.34) for g in (0.8, 0.7)),
      "the full factorial has every combination once")
run_keys = ["fuel_l_per_100km", "co2_g_per_km", "trace_miss_steps", "shifts"]
perf_keys = ["t_0_100_kmh_s", "v_max_kmh", "gradeability_pct"]
idx = {k: cols.index(k) for k in run_keys + perf_keys}
checked = 0
for r in res:
    if r[0] not in (0, 5):
        continue
    gears = [3.5, 2.1, 1.4, 1.0, r[4]]
    sets = ["--set", "vehicle.mass_kg=%r" % r[2], "--set", "vehicle.drag_coefficient=%r" % r[3],
            "--set", "transmission.gear_ratios=[%s]" % ", ".join(repr(g) for g in gears)]
    if r[1] == "perf":
        rc, out, err = run("perf", veh, "--json", *sets)
        keys = perf_keys
    else:
        cyc = "udds" if r[1] == "udds" else "hwfet"
        extra = [] if r[1] == "udds" else ["--method", "forward"]
        rc, out, err = run("run", veh, "--cycle", cyc, "--json", *extra, *sets)
        keys = run_keys
    j = json.loads(out)
    for k in keys:
        check(r[idx[k]] == j[k], "design %d %s %s: sweep %r, %s --json %r" % (r[0], r[1], k, r[idx[k]], r[1], j[k]))
        checked += 1
    for k in (perf_keys if r[1] != "perf" else run_keys):
        check(r[idx[k]] is None, "an output the analysis does not produce is NULL")
check(checked == 2 * (2 * len(run_keys) + len(perf_keys)), "values compared: %d" % checked)

# ---- stop and resume: identical rows --------------------------------------------------------
for jobs in ("1", "2"):
    dbk = os.path.join(tmp, "killed%s.sqlite" % jobs)
    rc, out, err = run("sweep", spec, "--out", dbk, "--jobs", jobs, "--json", extra_env={"PTSIM_SWEEP_STOP_AFTER": "2"})
    j = json.loads(out) if rc == 0 else {}
    check(rc == 0 and j.get("stopped") is True and j.get("chunks_written") == 2, "stopped after 2 chunks: %s %s" % (out, err))
    check(not os.path.exists(dbk) and os.path.exists(dbk + ".partial"), "a stopped sweep is only RESULTS.partial")
    part = rows(dbk + ".partial")
    check(len(part) == 2 * 3 * 3, "the partial database holds whole chunks: %d rows" % len(part))
    rc, out, err = run("sweep", spec, "--out", dbk, "--jobs", jobs, "--json")
    j = json.loads(out) if rc == 0 else {}
    check(rc == 0 and j.get("chunks_before") == 2 and j.get("chunks_written") == 1, "resume computes the last chunk: " + out)
    check(rows(dbk) == res, "stopped and resumed (%s jobs) = uninterrupted" % jobs)
    rc, out, err = run("sweep", spec, "--out", dbk, "--json")
    j = json.loads(out) if rc == 0 else {}
    check(rc == 0 and j.get("chunks_written") == 0 and rows(dbk) == res, "a finished sweep run again changes nothing")

# another spec against the same database: refused, the database untouched
other = write("other.yaml", open(spec).read().replace("1400", "1450"))
rc, out, err = run("sweep", other, "--out", db)
check(rc == 2 and "another spec" in err and err.count("\n") == 1, "another spec's database refused: %r" % err)
check(rows(db) == res, "the refused database is unchanged")

# ---- sampled designs -------------------------------------------------------------------------
lhs = write("lhs.yaml", f"""
vehicle: {veh}
parameters:
  vehicle.mass_kg: {{from: 1000, to: 1500}}
  vehicle.drag_coefficient: {{from: 0.25, to: 0.35}}
design: {{type: latin_hypercube, n: 20, seed: 7}}
analyses: [{{type: perf}}]
outputs: [v_max_kmh]
""")
dbl = os.path.join(tmp, "lhs.sqlite")
rc, out, err = run("sweep", lhs, "--out", dbl, "--jobs", "2")
check(rc == 0, "latin hypercube sweep: " + err)
lr = rows(dbl)
for k, (lo, hi) in ((2, (1000, 1500)), (3, (0.25, 0.35))):
    strata = sorted(int((r[k] - lo) / (hi - lo) * 20) for r in lr)
    check(strata == list(range(20)), "one point per stratum in each parameter: %s" % strata)
dbl2 = os.path.join(tmp, "lhs2.sqlite")
run("sweep", lhs, "--out", dbl2)
check(rows(dbl2) == lr, "the same seed gives the same design, with 1 or 2 threads")
sob = write("sobol.yaml", open(lhs).read().replace("{type: latin_hypercube, n: 20, seed: 7}", "{type: sobol, n: 3}"))
dbs = os.path.join(tmp, "sobol.sqlite")
rc, out, err = run("sweep", sob, "--out", dbs)
sr = rows(dbs, "design")
check(rc == 0 and len(sr) == 3 and all(abs(a - b) < 1e-12 for r, e in zip(sr, [(1250, 0.30), (1375, 0.275), (1125, 0.325)]) for a, b in zip((r[2], r[3]), e)),
      "the first Sobol points (0.5, 0.5), (0.75, 0.25), (0.25, 0.75): %s" % [(r[2], r[3]) for r in sr])

# ---- a failed design ----------------------------------------------------------------------
bad = write("baddesign.yaml", f"""
vehicle: {veh}
parameters:
  vehicle.mass_kg: [1250, -5]
analyses: [{{cycle: udds}}]
outputs: [fuel_l_per_100km]
""")
dbb = os.path.join(tmp, "bad.sqlite")
rc, out, err = run("sweep", bad, "--out", dbb, "--json")
br = rows(dbb)
check(rc == 0 and json.loads(out)["rows_failed"] == 1, "a design the model refuses is one failed row: %s %s" % (out, err))
check(br[0][3] == "ok" and br[1][3] == "failed" and "vehicle.mass_kg" in (br[1][4] or "") and br[1][5] is None,
      "the failed row has its message and no outputs: %s" % (br,))

# ---- Pareto front -----------------------------------------------------------------------------
dbp = os.path.join(tmp, "pareto.sqlite")
rc, out, err = run("sweep", spec, "--out", dbp, "--pareto", "udds.fuel_l_per_100km,-v_max_kmh", "--out-dir", tmp, "--json")
check(rc == 0, "sweep --pareto: " + err)
con = sqlite3.connect(dbp)
pts = con.execute("SELECT a.design, a.fuel_l_per_100km, b.v_max_kmh FROM results a JOIN results b USING (design) "
                  "WHERE a.analysis = 'udds' AND b.analysis = 'perf'").fetchall()
marked = sorted(r[0] for r in con.execute("SELECT design FROM pareto"))
con.close()
# brute force: minimise fuel, maximise top speed
expect = sorted(d for d, f, v in pts if not any((f2 <= f and v2 >= v) and (f2 < f or v2 > v) for _, f2, v2 in pts))
check(marked == expect and len(expect) >= 1, "pareto table = brute-force front: %s vs %s" % (marked, expect))
check(os.path.getsize(os.path.join(tmp, "pareto.svg")) > 1000 and os.path.exists(os.path.join(tmp, "pareto.png")),
      "the Pareto plot is written")

# ---- optimize --------------------------------------------------------------------------------
# v_max of this single-reduction BEV is motor-speed limited above final drive 3.5: v = k / N with
# k = 557.3 km/h; UDDS energy per km falls from N = 3.5 to about 4.75 (a scan), so a floor of
# 130 km/h binds at N = k / 130, about 4.29
opt = write("opt.yaml", f"""
vehicle: {bev}
parameters:
  transmission.final_drive_ratio: {{from: 3.5, to: 5.5}}
analyses: [{{cycle: udds}}, {{type: perf}}]
outputs: [battery_kwh_per_km, v_max_kmh]
optimize:
  objective: battery_kwh_per_km
  constraints:
    - {{output: v_max_kmh, min: 130}}
""")
rc, out, err = run("optimize", opt, "--json")
check(rc == 0, "optimize runs: " + err)
o = json.loads(out) if rc == 0 else {"optimum": {}, "constraints": [{}]}
fd = o["optimum"].get("transmission.final_drive_ratio")
con0 = o["constraints"][0]
check(set(o) >= {"optimum", "objective", "constraints", "evaluations", "algorithm"}, "optimize JSON keys: %s" % sorted(o))
check(con0.get("active") is True and abs(con0["value"] - 130) <= 0.13, "the top-speed floor is active: %s" % con0)
check(o.get("evaluations", 0) > 1 and "COBYLA" in o.get("algorithm", ""), "evaluations and algorithm: %s" % o)
# a fine scan of the feasible side: no point beats the optimum (tolerance: 1e-3 of the energy)
scan = write("scan.yaml", f"""
vehicle: {bev}
parameters:
  transmission.final_drive_ratio: {{from: 3.5, to: 5.5, steps: 41}}
analyses: [{{cycle: udds}}, {{type: perf}}]
outputs: [battery_kwh_per_km, v_max_kmh]
""")
dbscan = os.path.join(tmp, "scan.sqlite")
run("sweep", scan, "--out", dbscan)
con = sqlite3.connect(dbscan)
sc = con.execute("SELECT a.\"transmission.final_drive_ratio\", a.battery_kwh_per_km, b.v_max_kmh FROM results a JOIN results b "
                 "USING (design) WHERE a.analysis = 'udds' AND b.analysis = 'perf' ORDER BY 1").fetchall()
con.close()
feasible = [e for n, e, v in sc if v >= 130]
check(feasible and o["objective"] <= min(feasible) * (1 + 1e-3), "no feasible scan point beats the optimum: %s vs %s" %
      (o.get("objective"), min(feasible) if feasible else None))
k = sum(n * v for n, e, v in sc) / len(sc)
check(fd is not None and abs(fd - k / 130) < 0.01, "the optimum is on the constraint: N = %s, k / 130 = %s" % (fd, k / 130))

# unconstrained 1-D: against a fine scan (0.02 in N; a list holds at most 64 values) of the same interval
free = write("free.yaml", open(opt).read().replace(
    "  constraints:\n    - {output: v_max_kmh, min: 130}\n", "").replace("from: 3.5, to: 5.5", "from: 4.2, to: 5.4"))
rc, out, err = run("optimize", free, "--json")
f = json.loads(out) if rc == 0 else {"optimum": {}}
fine = write("fine.yaml", open(scan).read().replace("from: 3.5, to: 5.5, steps: 41", "from: 4.2, to: 5.4, steps: 61"))
dbf = os.path.join(tmp, "fine.sqlite")
run("sweep", fine, "--out", dbf)
con = sqlite3.connect(dbf)
fs = con.execute("SELECT \"transmission.final_drive_ratio\", battery_kwh_per_km FROM results WHERE analysis = 'udds'").fetchall()
con.close()
best_n, best_e = min(fs, key=lambda r: r[1])
check(rc == 0 and f["objective"] <= best_e * (1 + 1e-6) and abs(f["optimum"]["transmission.final_drive_ratio"] - best_n) <= 0.04,
      "unconstrained optimum %s at %s vs scan %s at %s" % (f.get("objective"), f["optimum"], best_e, best_n))

# ---- a key of named choices: the names in the spec and in the database --------------------------
named = write("named.yaml", f"""
vehicle: {veh}
parameters:
  engine.fuel: [gasoline, e10]
  vehicle.mass_kg: [1200, 1300]
analyses:
  - cycle: udds
outputs: [fuel_l_per_100km]
""")
dbn = os.path.join(tmp, "named.sqlite")
rc, out, err = run("sweep", named, "--out", dbn)
check(rc == 0, "a sweep over engine.fuel runs: " + err)
if rc == 0:
    got = sqlite3.connect(dbn).execute(
        'SELECT "engine.fuel", "vehicle.mass_kg", fuel_l_per_100km FROM results ORDER BY design').fetchall()
    check([(f, m) for f, m, _ in got] == [("gasoline", 1200.0), ("gasoline", 1300.0), ("e10", 1200.0), ("e10", 1300.0)],
          "the database stores each design's fuel by name: %s" % got)
    for f, m, fuel in got:
        rc2, out2, err2 = run("run", veh, "--cycle", "udds", "--set", "engine.fuel=" + f, "--set", "vehicle.mass_kg=%g" % m,
                              "--json")
        check(rc2 == 0 and json.loads(out2)["fuel_l_per_100km"] == fuel,
              "design %s, %g kg equals ptsim run --set engine.fuel=%s" % (f, m, f))
    check(got[0][2] != got[2][2], "the two fuels give different results")

# ---- bad input --------------------------------------------------------------------------------
cases = [
    ("unknown spec key", "vehicle: V\nparameter:\n  vehicle.mass_kg: [1]\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     ":2:1: parameter: unknown key", "did you mean 'parameters'"),
    ("unknown vehicle key", "vehicle: V\nparameters:\n  vehicle.mass_gk: [1000]\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     ":3:3: parameters.vehicle.mass_gk: unknown key", "did you mean 'vehicle.mass_kg'"),
    ("empty list", "vehicle: V\nparameters:\n  vehicle.mass_kg: []\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     ":3:20: parameters.vehicle.mass_kg: empty list", None),
    ("empty range", "vehicle: V\nparameters:\n  vehicle.mass_kg: {from: 1000, to: 1200, steps: 0}\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     "parameters.vehicle.mass_kg: empty range", None),
    ("backward step", "vehicle: V\nparameters:\n  vehicle.mass_kg: {from: 1000, to: 1200, step: -10}\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     "parameters.vehicle.mass_kg: empty range", None),
    ("output nobody produces", "vehicle: V\nparameters:\n  vehicle.mass_kg: [1000]\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg, v_max_kmh]\n",
     ":5:20: outputs[1]: no analysis produces this output", None),
    ("constraint on an output nobody produces", "vehicle: V\nparameters:\n  vehicle.mass_kg: {from: 1000, to: 1200}\n"
     "analyses: [{cycle: udds}]\noutputs: [fuel_kg]\noptimize:\n  objective: fuel_kg\n  constraints:\n    - {output: t_0_100_kmh_s, max: 10}\n",
     "optimize.constraints[0].output:", "no analysis produces"),
    ("unknown output", "vehicle: V\nparameters:\n  vehicle.mass_kg: [1000]\nanalyses: [{cycle: udds}]\noutputs: [fuel_l_per_100_km]\n",
     "outputs[0]: unknown output", "did you mean 'fuel_l_per_100km'"),
    ("a number for a key of named choices", "vehicle: V\nparameters:\n  engine.fuel: [gasoline, 1]\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     ":3:27: parameters.engine.fuel: unknown choice (got 1", "gasoline|"),
    ("a range for a key of named choices", "vehicle: V\nparameters:\n  engine.fuel: {from: 0, to: 1}\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     "parameters.engine.fuel: a key of named choices takes a list of names", None),
    ("continuous range in a full factorial", "vehicle: V\nparameters:\n  vehicle.mass_kg: {from: 1000, to: 1200}\nanalyses: [{cycle: udds}]\noutputs: [fuel_kg]\n",
     "needs steps or step", None),
]
for name, text, want, want2 in cases:
    p = write("bad.yaml", text.replace("vehicle: V", "vehicle: " + veh))
    dbx = os.path.join(tmp, "never.sqlite")
    rc, out, err = run("sweep", p, "--out", dbx)
    if "optimize" in text:
        rc, out, err = run("optimize", p)
    ok = rc == 2 and want in err and err.count("\n") == 1 and err.startswith(p) and (want2 is None or want2 in err)
    check(ok, "%s: exit 2 and one line with %r: rc %d %r" % (name, want, rc, err))
    check(not os.path.exists(dbx) and not os.path.exists(dbx + ".partial"), name + ": no database created")
rc, out, err = run("sweep", opt, "--out", os.path.join(tmp, "opt.sqlite"))
check(rc == 2 and ":4:3: parameters.transmission.final_drive_ratio: a full factorial design needs steps" in err
      and not os.path.exists(os.path.join(tmp, "opt.sqlite.partial")), "a sweep of an optimize spec's continuous range: %r" % err)
ro = os.path.join(tmp, "ro")
os.mkdir(ro)
os.chmod(ro, 0o555)
if os.access(ro, os.W_OK):  # root writes anywhere: use a path under a file instead
    rodb = os.path.join(spec, "x.sqlite")
else:
    rodb = os.path.join(ro, "x.sqlite")
rc, out, err = run("sweep", spec, "--out", rodb)
check(rc == 2 and "--out: cannot write" in err and err.count("\n") == 1, "an output folder that cannot be written: %r" % err)
rc, out, err = run("sweep", spec, "--out", db, "--pareto", "fuel_l_per_100km")
check(rc == 2 and "--pareto takes two outputs" in err, "--pareto with one output: %r" % err)
rc, out, err = run("sweep", spec, "--out", os.path.join(tmp, "p.sqlite"), "--pareto", "fuel_kg,v_max_kmh")
check(rc == 2 and "--pareto" in err and not os.path.exists(os.path.join(tmp, "p.sqlite")), "--pareto output not in the spec: %r" % err)

os.chmod(ro, 0o755)
shutil.rmtree(tmp)
sys.exit(t.summary())
