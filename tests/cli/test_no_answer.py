#!/usr/bin/env python3
"""Answers that admit they have none (docs/testing.md, "Answers that admit they have none"):
a figure that has no value is null with a reason, or the command refuses, never a number.

usage: test_no_answer.py PTSIM   (PTSIM_SOURCE_DIR in the environment names the source tree)

Cases:
- per-distance figures over no distance: a cycle that stands still, and a vehicle that cannot
  move, in the native and the FASTSim model (conventional and battery-electric): distance
  exactly 0 (not a round-off of either sign), every per-distance figure null, and the reason
  under per_distance_null_reason; a run that moves has the reason null and the figures numbers;
- coastdown --fit: a simulated coast-down fits (exit 0, A, B, C back, rcond reported); a
  constant-speed trace (the coefficients not identifiable) and an accelerating trace (the road
  load not a drag) exit 1 with one line giving the reason, with and without --no-b;
- engine fit-mt on a flat map (every torque the same): r_squared null with its reason; on the
  shipped map a number with the reason null;
- engine cycle at extreme ratios (compression, cut-off, pressure 1e300, heat input 1e300): exit
  2 with one line naming the option and the allowed range; the edge r = 1000 computes;
- run with an accessory load the engine cannot serve: --accessory-w 1e9 exits 1 with one line;
  a load above what the engine gives at the run's speeds (70 kW) is counted as the engine's work
  up to full load (engine_loss_j > 0: it was -29 MJ, the efficiency 1.43), the accessories
  getting the rest and accessory_unserved_j the remainder of their demand; a normal load (1 kW)
  is served in full.
Prints "N passed, N failed".
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clitest  # noqa: E402

PTSIM = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "ptsim"
SRC = os.environ.get("PTSIM_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
VEH = os.path.join(SRC, "data", "vehicles")
DB = os.path.join(VEH, "fastsim", "FASTSim_py_veh_db.csv")
DB2 = os.path.join(VEH, "fastsim", "fastsim-2", "FASTSim_py_veh_db.csv")
T = clitest.Tally()
PER_DISTANCE = ["fuel_l_per_100km", "co2_g_per_km", "mpg_us", "mpgge", "battery_kwh_per_km",
                "battery_kwh_per_mi", "wall_kwh_per_100km"]


def run(*args):
    return subprocess.run([PTSIM, *args], capture_output=True, text=True, timeout=300)


def run_json(*args):
    p = run(*args, "--json")
    try:
        return p.returncode, json.loads(p.stdout), p.stderr
    except ValueError:
        return p.returncode, None, p.stderr


def no_distance(what, args):
    rc, d, err = run_json(*args)
    if not T.check(rc == 0 and d is not None, f"{what}: exit 0 with JSON ({rc}: {err.strip()})"):
        return
    T.check(d["distance_km"] == 0 and str(d["distance_km"]) == "0", f"{what}: distance exactly 0 ({d['distance_km']!r})")
    for k in PER_DISTANCE:
        T.check(d[k] is None, f"{what}: {k} null ({d[k]!r})")
    T.check(d.get("per_distance_null_reason") == "no distance covered: the vehicle did not move",
            f"{what}: the reason ({d.get('per_distance_null_reason')!r})")


def moved(what, args):
    rc, d, err = run_json(*args)
    if not T.check(rc == 0 and d is not None, f"{what}: exit 0 with JSON ({rc}: {err.strip()})"):
        return
    T.check(d["distance_km"] > 1.0, f"{what}: it moved ({d['distance_km']!r})")
    T.check("per_distance_null_reason" in d and d["per_distance_null_reason"] is None, f"{what}: reason null")
    # mpg_us of a battery-electric run is null (no fuel: not applicable), the rest are numbers
    T.check(all(isinstance(d[k], (int, float)) for k in PER_DISTANCE if k != "mpg_us"), f"{what}: figures are numbers")
    T.check(d["battery_kwh_per_km"] > 0 or d["fuel_l_per_100km"] > 0, f"{what}: a consumption")


with tempfile.TemporaryDirectory() as tmp:
    still = os.path.join(tmp, "still.csv")
    with open(still, "w") as f:
        f.write("time_s,speed_mps\n" + "".join(f"{i},0\n" for i in range(31)))
    corolla, leaf = os.path.join(tmp, "corolla.yaml"), os.path.join(tmp, "leaf.yaml")
    T.check(run("import", "fastsim", DB, "--id", "1", "-o", corolla).returncode == 0, "import the conventional vehicle")
    T.check(run("import", "fastsim", DB2, "--id", "19", "-o", leaf).returncode == 0, "import the BEV")
    for v in ("compact_gasoline.yaml", "bev_compact.yaml"):
        for method in ("backward", "forward"):
            no_distance(f"native {v} {method} standing cycle",
                        ["run", os.path.join(VEH, v), "--cycle", still, "--method", method])
            # 99 % of the power lost in the transmission: the vehicle cannot start
            no_distance(f"native {v} {method} cannot move",
                        ["run", os.path.join(VEH, v), "--cycle", "udds", "--method", method,
                         "--set", "transmission.loss_fraction=0.99"])
        moved(f"native {v} udds", ["run", os.path.join(VEH, v), "--cycle", "udds"])
    for v in (corolla, leaf):
        name = os.path.basename(v)
        no_distance(f"fastsim {name} standing cycle", ["run", v, "--cycle", still, "--model", "fastsim"])
        moved(f"fastsim {name} udds", ["run", v, "--cycle", "udds", "--model", "fastsim"])
    # a 1 W engine cannot move the car
    no_distance("fastsim corolla cannot move",
                ["run", corolla, "--cycle", "udds", "--model", "fastsim", "--set", "fastsim.fc_max_kw=0.001"])


def coast(path, a_n, b_n, c_n, m_kg, v0_mps, n):
    """a coast-down from v0, m dv/dt = -(A + B v + C v^2), 1-s samples, 100 Euler steps each"""
    v, rows = v0_mps, []
    for i in range(n):
        rows.append(f"{i},{v!r}\n")
        for _ in range(100):
            v -= (a_n + b_n * v + c_n * v * v) / m_kg * 0.01
    with open(path, "w") as f:
        f.write("time_s,speed_mps\n" + "".join(rows))


def one_line(err, what):
    lines = [l for l in err.splitlines() if l.strip()]
    return len(lines) == 1 and what in lines[0]


with tempfile.TemporaryDirectory() as tmp:
    good, const, acc = (os.path.join(tmp, n + ".csv") for n in ("good", "const", "acc"))
    coast(good, 150.0, 2.0, 0.4, 1500.0, 36.0, 120)
    coast(const, 0.0, 0.0, 0.0, 1500.0, 20.0, 60)
    coast(acc, -150.0, -2.0, -0.4, 1500.0, 20.0, 60)
    rc, d, err = run_json("coastdown", "--fit", good, "--mass-kg", "1500")
    T.check(rc == 0 and d is not None, f"coastdown fit of a coast-down: exit 0 ({rc}: {err.strip()})")
    if d:
        # the Euler integration of the data is not the fit's RK4: 1e-3 relative
        T.check(abs(d["a_n"] / 150.0 - 1) < 1e-3 and abs(d["c_n_per_mps2"] / 0.4 - 1) < 1e-3, f"coastdown A, C back ({d})")
        T.check(d["rcond"] > 1e-4, f"coastdown rcond of a good fit ({d['rcond']})")
    for extra in ([], ["--no-b"]):
        p = run("coastdown", "--fit", const, "--mass-kg", "1500", *extra)
        T.check(p.returncode == 1 and one_line(p.stderr, "cannot identify the coefficients") and p.stdout == "",
                f"coastdown {extra} constant speed: exit 1, the reason ({p.returncode}: {p.stderr!r})")
        p = run("coastdown", "--fit", acc, "--mass-kg", "1500", *extra, "--json")
        T.check(p.returncode == 1 and one_line(p.stderr, "not a drag") and p.stdout == "",
                f"coastdown {extra} accelerating: exit 1, the reason ({p.returncode}: {p.stderr!r})")

MAP = os.path.join(SRC, "data", "components", "engines", "example_part_throttle_map.csv")
with tempfile.TemporaryDirectory() as tmp:
    flat = os.path.join(tmp, "flat.csv")
    rows = [l for l in open(MAP).read().splitlines() if l and not l.startswith("#")]
    with open(flat, "w") as f:
        f.write(rows[0] + "\n" + "".join(",".join(r.split(",")[:2] + ["37.3"]) + "\n" for r in rows[1:]))
    rc, d, err = run_json("engine", "fit-mt", flat)
    T.check(rc == 0 and d is not None and d["r_squared"] is None and
            d.get("r_squared_null_reason") == "the measured torques do not vary: R^2 is undefined",
            f"fit-mt flat map: R^2 null with the reason ({rc}: {d and d.get('r_squared')} {err.strip()})")
    rc, d, err = run_json("engine", "fit-mt", MAP)
    T.check(rc == 0 and d is not None and 0.99 < d["r_squared"] <= 1 and d["r_squared_null_reason"] is None,
            f"fit-mt shipped map: R^2 a number ({rc}: {d and d.get('r_squared')})")

for args, field in ((["otto", "--compression-ratio", "1e300"], "compression_ratio"),
                    (["diesel", "--compression-ratio", "1e300"], "compression_ratio"),
                    (["diesel", "--compression-ratio", "18", "--cutoff-ratio", "1e300"], "cutoff_ratio"),
                    (["dual", "--compression-ratio", "18", "--cutoff-ratio", "1e300"], "cutoff_ratio"),
                    (["otto", "--compression-ratio", "10", "--pressure-ratio", "1e300"], "pressure_ratio"),
                    (["otto", "--compression-ratio", "10", "--heat-input-kj-per-kg", "1e300"], "heat_input_kj_per_kg")):
    p = run("engine", "cycle", "--type", *args, "--json")
    T.check(p.returncode == 2 and one_line(p.stderr, field + ":") and "expected" in p.stderr and p.stdout == "",
            f"engine cycle {args}: exit 2, one line with the range ({p.returncode}: {p.stderr!r})")
rc, d, err = run_json("engine", "cycle", "--type", "otto", "--compression-ratio", "1000")
T.check(rc == 0 and d is not None and 0.9 < d["thermal_efficiency"] < 1, f"engine cycle r = 1000 computes ({rc}: {err})")

CAR = os.path.join(VEH, "compact_gasoline.yaml")
p = run("run", CAR, "--cycle", "udds", "--accessory-w", "1e9", "--json")
T.check(p.returncode == 1 and one_line(p.stderr, "engine.accessory_power_w: the engine cannot serve") and p.stdout == "",
        f"run --accessory-w 1e9: exit 1, one line ({p.returncode}: {p.stderr!r})")
rc, d, err = run_json("run", CAR, "--cycle", "udds", "--accessory-w", "70000")
e = d["energy"] if d else {}
T.check(rc == 0 and d is not None and d["accessory_unserved_j"] > 0 and e["engine_loss_j"] > 0 and
        0 < d["mean_engine_efficiency"] < 1 and
        abs(e["accessory_j"] + d["accessory_unserved_j"] - 70000 * d["engine_on_s"]) <= 1e-9 * 70000 * d["engine_on_s"],
        f"run --accessory-w 70000: the engine's work up to full load, the rest unserved "
        f"({rc}: {d and (d.get('accessory_unserved_j'), e.get('engine_loss_j'), d.get('mean_engine_efficiency'))})")
rc, d, err = run_json("run", CAR, "--cycle", "udds", "--accessory-w", "1000")
T.check(rc == 0 and d is not None and 0 < d["mean_engine_efficiency"] < 1 and d["mean_engine_efficiency_null_reason"] is None
        and d["accessory_unserved_j"] == 0,
        f"run --accessory-w 1000: an efficiency ({rc}: {d and d.get('mean_engine_efficiency')})")

sys.exit(T.summary())
