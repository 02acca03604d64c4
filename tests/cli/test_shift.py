#!/usr/bin/env python3
"""CLI tests of `ptsim shift`: the --json keys tools rely on (shift_duration_s,
min_output_torque_nm, torque_hole_j, clutch_energy_j, max_jerk_mps3, type, from, to, events,
speed_kmh, assumed), the AMT on a manual vehicle without the shift keys (defaults listed under
`assumed`), the type taken from transmission.type, the energy balance closing, the --out files
(shift.csv with its columns, three plots), and bad input: --from equal to --to, a gear out of
range, an unknown --type, --type at without a converter, a missing --from: one line on stderr,
nothing on stdout, no output file, exit 2.

usage: test_shift.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)
"""
import csv, json, math, os, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, run_ptsim, test_env

exe = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
env = test_env(src)
t = Tally()
tmp = tempfile.mkdtemp(prefix="pt_shift_")

# a manual car with neither shift_time_s nor gearbox inertias nor a converter
CAR = """\
name: shift test car
environment: {air_density_kg_m3: 1.2, gravity_mps2: 9.81}
vehicle: {mass_kg: 1400, frontal_area_m2: 2.2, drag_coefficient: 0.30, rolling_resistance_coefficient: 0.010}
tyres: {rolling_radius_m: 0.31, wheels_inertia_kgm2: 2.8}
engine:
  inertia_kgm2: 0.18
  full_load_torque: {speed_rpm: [1000, 2000, 3000, 4000, 5000, 6000], torque_nm: [110, 150, 170, 175, 165, 145]}
transmission: {gear_ratios: [3.6, 2.1, 1.4, 1.03, 0.81], final_drive_ratio: 4.06, efficiency: 0.94}
"""
car = os.path.join(tmp, "car.yaml")
open(car, "w").write(CAR)
at_car = os.path.join(src, "tests", "shift", "flat_torque_at.yaml")
KEYS = ["shift_duration_s", "min_output_torque_nm", "torque_hole_j", "clutch_energy_j", "max_jerk_mps3", "type",
        "from", "to", "events", "speed_kmh", "assumed"]


def shift_json(*args):
    rc, out, err = run_ptsim(exe, env, "shift", *args, "--json")
    if not t.check(rc == 0, "shift %s: exit 0 (got %d: %s)" % (" ".join(args), rc, err.strip())):
        return None
    return json.loads(out)


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


# the AMT on the manual car: the interruption and the input inertia assumed
d = shift_json(car, "--type", "amt", "--from", "1", "--to", "2")
if d:
    for k in KEYS:
        t.check(k in d, "amt: key %s" % k)
    t.check(d["type"] == "amt" and d["from"] == 1 and d["to"] == 2, "amt: type, from, to echoed")
    t.check(all(finite(d[k]) for k in KEYS[:5]), "amt: the figures are finite numbers")
    t.check(d["locked"] is True, "amt: the main clutch locks again")
    t.check(abs(d["interruption_s"] - 0.5) < 1e-9, "amt: the default interruption 0.5 s (got %r)" % d["interruption_s"])
    t.check(d["assumed"] == ["transmission.shift_time_s", "transmission.gearbox_inertia_kgm2"],
            "amt: assumed lists the defaults taken (got %r)" % d["assumed"])
    t.check(abs(d["energy_residual_j"]) < 1e-5 * d["engine_work_j"], "amt: the energy balance closes")
    t.check(d["torque_hole_j"] > 0 and d["clutch_energy_j"] > 0, "amt: a torque hole and clutch losses")
    t.check(d["shift_duration_s"] > d["interruption_s"], "amt: the shift lasts longer than its interruption")
    t.check(any(e["element"] == "main_clutch" and e["to"] == "free" for e in d["events"]), "amt: main clutch goes free")
    # the configured interruption is the measured one
    d2 = shift_json(car, "--type", "amt", "--from", "1", "--to", "2", "--set", "transmission.shift_time_s=0.3")
    if d2:
        t.check(abs(d2["interruption_s"] - 0.3) < 1e-9, "amt: interruption = shift_time_s (got %r)" % d2["interruption_s"])
        t.check(d2["assumed"] == ["transmission.gearbox_inertia_kgm2"], "amt: shift_time_s no longer assumed")
        t.check(d2["torque_hole_j"] < d["torque_hole_j"], "amt: a shorter interruption, a smaller hole")

# the DCT up and down at a given speed
up = shift_json(car, "--type", "dct", "--from", "2", "--to", "3", "--speed-kmh", "60")
down = shift_json(car, "--type", "dct", "--from", "3", "--to", "2", "--speed-kmh", "60")
if up and down:
    t.check(abs(up["speed_kmh"] - 60) < 1e-9, "dct: --speed-kmh used")
    t.check(up["assumed"] == [], "dct: nothing assumed")
    t.check(up["locked"] and down["locked"], "dct: the on-coming clutch locks both ways")
    # the upshift's duration: the torque phase plus about the inertia phase (defaults 0.2 + 0.3 s)
    t.check(0.4 < up["shift_duration_s"] < 0.6, "dct up: duration near 0.5 s (got %r)" % up["shift_duration_s"])
    # the power-on downshift: the inertia phase first (the off-going clutch slips, the engine runs up),
    # then the torque phase; the upshift the other way round
    t.check(up["phase_order"] == "torque_then_inertia" and down["phase_order"] == "inertia_then_torque",
            "dct: phase orders (got %r, %r)" % (up["phase_order"], down["phase_order"]))
    t.check(down["events"][0]["element"] == "offgoing" and up["events"][0]["element"] == "oncoming",
            "dct: the downshift's first event is the off-going clutch's, the upshift's the on-coming's")
    t.check(all(e["t_s"] >= down["t_shift_s"] + down["inertia_phase_s"] - 1e-9
                for e in down["events"] if e["element"] == "oncoming"),
            "dct down: the on-coming clutch moves only after the inertia phase")
    t.check(down["min_output_torque_nm"] > -1e-6 and up["min_output_torque_nm"] > 0,
            "dct: neither the downshift nor the upshift drags the output back (got %r, %r)"
            % (down["min_output_torque_nm"], up["min_output_torque_nm"]))
    for name, r in (("up", up), ("down", down)):
        t.check(abs(r["energy_residual_j"]) < 1e-5 * r["engine_work_j"], "dct %s: the energy balance closes" % name)
    half = shift_json(car, "--type", "dct", "--from", "2", "--to", "3", "--speed-kmh", "60",
                      "--set", "transmission.shift.inertia_phase_s=0.15")
    if half:
        t.check(half["shift_duration_s"] < up["shift_duration_s"] - 0.1, "dct: a shorter inertia phase, a shorter shift")
    red = shift_json(car, "--type", "dct", "--from", "2", "--to", "3", "--speed-kmh", "60", "--torque-reduction", "0.5")
    if red:
        t.check(red["clutch_energy_j"] < up["clutch_energy_j"], "dct: the torque reduction lowers the clutch energy")

# the AT: type from the file, lock-up closed from 30 km/h in second gear
at = shift_json(at_car, "--from", "2", "--to", "3", "--speed-kmh", "60")
if at:
    t.check(at["type"] == "at" and at["assumed"] == [], "at: type from transmission.type, lock-up closed by schedule")
    t.check(at["converter"] == "locked" and at["converter_energy_j"] == 0, "at: converter locked at 60 km/h")
# below the lock-up speed the converter is open in the shift (the converter element), or forced locked
at1 = shift_json(at_car, "--from", "1", "--to", "2", "--speed-kmh", "20")
at1l = shift_json(at_car, "--from", "1", "--to", "2", "--speed-kmh", "20", "--converter", "locked")
if at1 and at1l:
    t.check(at1["assumed"] == [] and at1["converter"] == "open" and at1l["converter"] == "locked",
            "at: open below the lock-up speed, locked when forced (got %r, %r)" % (at1["converter"], at1l["converter"]))
    t.check(at1["converter_energy_j"] > 0 and abs(at1["energy_residual_j"]) < 1e-5 * at1["engine_work_j"],
            "at open: the converter dissipates and the balance with its loss closes")
    t.check(at1["max_jerk_mps3"] < at1l["max_jerk_mps3"], "at: the open converter softens the upshift's jerk")
    nolock = shift_json(at_car, "--from", "1", "--to", "2", "--speed-kmh", "20", "--set", "transmission.converter.lockup_speed_kmh=0")
    if nolock:
        t.check(nolock["assumed"] == ["transmission.converter.lockup_speed_kmh"] and nolock["converter"] == "open",
                "at: without a lock-up schedule the converter is taken open and that is listed")

# --out: the CSV and the plots
out = os.path.join(tmp, "out")
rc, so, err = run_ptsim(exe, env, "shift", car, "--type", "dct", "--from", "1", "--to", "2", "--out", out)
if t.check(rc == 0, "--out: exit 0 (%s)" % err.strip()):
    for f in ("shift.csv", "summary.json", "shift_output_torque.svg", "shift_output_torque.png", "shift_engine_speed.svg",
              "shift_engine_speed.png", "shift_clutch_torques.svg", "shift_clutch_torques.png"):
        t.check(os.path.isfile(os.path.join(out, f)), "--out: %s written" % f)
    rows = list(csv.reader(open(os.path.join(out, "shift.csv"))))
    t.check(rows[0] == ["time_s", "engine_speed_rpm", "engine_torque_nm", "output_torque_nm", "offgoing_torque_nm",
                        "oncoming_torque_nm", "vehicle_accel_mps2", "jerk_mps3"], "--out: shift.csv header (%r)" % rows[0])
    t.check(len(rows) > 1000 and float(rows[1][0]) == 0.0, "--out: a row every millisecond from 0")

# --out of an AT with the converter open: the lock-up clutch and the turbine columns
out3 = os.path.join(tmp, "out3")
rc, so, err = run_ptsim(exe, env, "shift", at_car, "--from", "1", "--to", "2", "--speed-kmh", "20", "--out", out3)
if t.check(rc == 0, "--out at open: exit 0 (%s)" % err.strip()):
    rows = list(csv.reader(open(os.path.join(out3, "shift.csv"))))
    t.check(rows[0][4:7] == ["offgoing_torque_nm", "oncoming_torque_nm", "lockup_clutch_torque_nm"]
            and rows[0][-2:] == ["turbine_speed_rpm", "turbine_torque_nm"], "--out at open: header (%r)" % rows[0])
    last = rows[-1]
    t.check(float(last[1]) > float(last[-2]) > 0, "--out at open: the pump (engine) turns faster than the turbine")

# --json --out: summary.json is the printed object
out2 = os.path.join(tmp, "out2")
rc, so, err = run_ptsim(exe, env, "shift", car, "--type", "amt", "--from", "2", "--to", "3", "--json", "--out", out2)
if t.check(rc == 0, "--json --out: exit 0 (%s)" % err.strip()):
    t.check(json.load(open(os.path.join(out2, "summary.json"))) == json.loads(so), "--json --out: summary.json = stdout")

# bad input: one line, exit 2, nothing on stdout, no files
BAD = [
    (["--type", "dct", "--from", "2", "--to", "2"], "--to"),
    (["--type", "dct", "--from", "7", "--to", "2"], "--from"),
    (["--type", "dct", "--from", "1", "--to", "0"], "--to"),
    (["--type", "cvt", "--from", "1", "--to", "2"], "--type"),
    (["--type", "at", "--from", "1", "--to", "2"], "transmission.converter.speed_ratio"),
    (["--type", "dct", "--from", "1", "--to", "2", "--converter", "half"], "--converter"),
    (["--from", "1", "--to", "2"], "--type"),
    (["--type", "amt", "--to", "2"], "--from"),
    (["--type", "amt", "--from", "1", "--to", "2", "--throttle", "1.5"], "--throttle"),
]
for k, (args, word) in enumerate(BAD):
    bad_out = os.path.join(tmp, "bad%d" % k)
    rc, so, err = run_ptsim(exe, env, "shift", car, *args, "--out", bad_out)
    lines = err.strip().splitlines()
    t.check(rc == 2, "bad %s: exit 2 (got %d)" % (" ".join(args), rc))
    t.check(len(lines) == 1 and word in lines[0], "bad %s: one line naming %s (got %r)" % (" ".join(args), word, err))
    t.check(so == "" and not os.path.exists(bad_out), "bad %s: no output" % " ".join(args))

sys.exit(t.summary())
