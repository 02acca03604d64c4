#!/usr/bin/env python3
"""Allocation-failure injection through the real binary: for each command below, run it with
PTSIM_FAIL_ALLOC=k (the test hook read by cli/main.c, docs/testing.md) for k = 1, 2, ... until
the command no longer reaches the k-th allocation and succeeds. Every failing run must exit 1
with exactly one line on stderr, and must not crash (no signal, no sanitizer report).

usage: test_alloc_fail.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)
"""
import os, shutil, subprocess, sys, tempfile

exe = sys.argv[1]
src = os.environ.get("PTSIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
MAX_K = 5000  # far above the allocations of any command below
runs = 0
failures = []

tmp = tempfile.mkdtemp(prefix="pt_alloc_")
# a 30 s trace, so that each run is short
cycle = os.path.join(tmp, "short.csv")
with open(cycle, "w") as f:
    f.write("time_s,speed_kmh\n" + "".join(f"{t},{v}\n" for t, v in
            [(0, 0), (4, 8), (8, 24), (12, 38), (16, 45), (20, 46), (24, 30), (28, 6), (30, 0)]))
# the header and two rows (conventional, battery-electric) of the FASTSim database
db = os.path.join(tmp, "two.csv")
with open(os.path.join(src, "data", "vehicles", "fastsim", "FASTSim_py_veh_db.csv")) as f:
    lines = f.readlines()
with open(db, "w") as f:
    f.write(lines[0] + "".join(l for l in lines[1:] if l.startswith(("1,", "17,"))))

# a vehicle with inline curves: few allocations, so that every k stays affordable
small = os.path.join(tmp, "small.yaml")
with open(small, "w") as f:
    f.write("name: small\n"
            "vehicle: {mass_kg: 1250, frontal_area_m2: 2.1, drag_coefficient: 0.31, drive: front}\n"
            "tyres: {rolling_radius_m: 0.30}\n"
            "engine:\n  fuel: gasoline\n"
            "  full_load_torque: {speed_rpm: [1000, 3000, 6000], torque_nm: [120, 160, 130]}\n"
            "  idle_speed_rpm: 800\n  max_speed_rpm: 6000\n"
            "transmission: {gear_ratios: [3.5, 2.1, 1.4, 1.0, 0.8], final_drive_ratio: 4.1}\n")
out = os.path.join(tmp, "out")
# a mechanics model: two inertias and a clutch that engages by a step (one event)
mech = os.path.join(tmp, "mech.yaml")
with open(mech, "w") as f:
    f.write("simulation: {t_end_s: 0.1, dt_out_s: 0.01}\n"
            "signals: {u: {type: step, height: 1, start_s: 0.05}}\n"
            "elements:\n"
            "  J1: {type: inertia, inertia_kgm2: 1}\n"
            "  c: {type: clutch, mu: 0.5, fn_max_n: 20, input: u}\n"
            "  J2: {type: inertia, inertia_kgm2: 2}\n"
            "connections: [[J1.flange_b, c.flange_a], [c.flange_b, J2.flange_a]]\n"
            "initial: {J1.w: 10}\n")

commands = [
    ["cycle", "stats", "hwfet"],
    ["run", small, "--cycle", cycle, "--fuel-model", "willans"],
    ["perf", small],
    ["coastdown", small],
    ["roadload", small],
    ["mechanics", mech],
    ["shift", small, "--type", "amt", "--from", "1", "--to", "2", "--t-end-s", "0.3"],
]
# More allocations: --json (cJSON allocates through the same hook), the engine fit, the batch
# (a database of ~90 text columns, about 300 allocations), --out (plots, 0.1 s a run). Under the
# sanitizer build (make test-asan sets ASAN_OPTIONS) a process costs 0.1 to 0.7 s, so these are
# swept in the normal build only; test_alloc_fail.c sweeps the same library sequences (database,
# batch, plots) under ASan.
if "ASAN_OPTIONS" not in os.environ:
    commands += [
        ["coastdown", small, "--json"],
        ["engine", "fit-mt", os.path.join(src, "data", "components", "engines", "example_part_throttle_map.csv"),
         "--engine", small],
        ["fastsim", "batch", db, "--jobs", "1"],
        ["run", small, "--cycle", cycle, "--fuel-model", "willans", "--out", out],
        ["mechanics", mech, "--json", "--out", os.path.join(tmp, "mech_out")],
        ["clutch", "engage", small, "--set", "engine.inertia_kgm2=0.15", "--t-end-s", "1", "--json", "--out",
         os.path.join(tmp, "clutch_out")],
        ["driveline", small, "--model", "shaft", "--set", "driveline.shaft_stiffness_nm_per_rad=12000", "--set",
         "engine.inertia_kgm2=0.15", "--t-end-s", "0.05", "--points", "5", "--json"],
        ["clutch", "spring", "--outer-diameter-mm", "220", "--inner-diameter-mm", "160", "--thickness-mm", "2.2",
         "--cone-height-mm", "3.5", "--installed-deflection-mm", "4.5", "--json", "--out", os.path.join(tmp, "spring_out")],
    ]

env = dict(os.environ)
for args in commands:
    name = " ".join(a if not a.startswith("/") else os.path.basename(a) for a in args)
    k = 0
    while True:
        k += 1
        env["PTSIM_FAIL_ALLOC"] = str(k)
        p = subprocess.run([exe] + args, capture_output=True, text=True, timeout=120, env=env)
        if p.returncode == 0:
            break
        lines = p.stderr.splitlines()
        ok = p.returncode == 1 and len(lines) == 1 and "test hook" not in p.stderr
        runs += 1
        if not ok:
            failures.append(f"{name}: allocation {k}: exit {p.returncode}, stderr: {p.stderr.strip()[:600]}")
        if not ok or k >= MAX_K:
            break
    if not (p.returncode == 0 and k > 1):
        failures.append(f"{name}: no clean run after {k} (exit {p.returncode})")
    print(f"{name}: {k - 1} allocations, each failed in turn")

shutil.rmtree(tmp, ignore_errors=True)
for f in failures:
    print("FAIL", f)
print(f"{runs} failing runs checked, {len(failures)} failed")
sys.exit(1 if failures else 0)
