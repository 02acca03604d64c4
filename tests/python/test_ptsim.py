"""test_ptsim.py - the Python package against the CLI: for the same inputs every key of a Python
result equals the CLI's --json value (exactly: the CLI prints the shortest text that reads back
as the same double, so equal doubles are expected and any difference is a different figure);
errors carry the CLI's one-line message; arrays have their shapes and dtypes; threads give the
serial results; the FASTSim fleet call equals `ptsim fastsim batch --json`.

Run by ctest (python.pytest) with PTSIM_BIN (the CLI), PTSIM_SOURCE_DIR and PYTHONPATH set to
the build's python/ folder."""
import json
import math
import os
import subprocess
import threading

import numpy as np
import pytest

import ptsim

SRC = os.environ.get("PTSIM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("PTSIM_BIN", os.path.join(SRC, "build", "ptsim"))
VEH = os.path.join(SRC, "data", "vehicles")
DB = os.path.join(VEH, "fastsim", "FASTSim_py_veh_db.csv")


def cli(*args, ok=True):
    p = subprocess.run([BIN, *args], capture_output=True, text=True, cwd=SRC)
    if ok:
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout)
    return p


def same(py, ref, path=""):
    """Every key of py equals ref's (None in the JSON is NaN or None in Python). Returns the
    number of leaf values compared."""
    n = 0
    if isinstance(ref, dict):
        assert isinstance(py, dict), path
        for k in py:
            assert k in ref, "%s%s: not a key of the CLI's output" % (path, k)
            n += same(py[k], ref[k], path + k + ".")
        return n
    if isinstance(ref, list):
        py = list(py)
        assert len(py) == len(ref), path
        for i, (a, b) in enumerate(zip(py, ref)):
            n += same(a, b, "%s[%d]" % (path, i))
        return n
    if ref is None:
        assert py is None or (isinstance(py, float) and math.isnan(py)), "%s: %r, CLI null" % (path, py)
    elif isinstance(ref, bool) or isinstance(ref, str):
        assert py == ref, "%s: %r, CLI %r" % (path, py, ref)
    else:
        assert float(py) == float(ref), "%s: %r, CLI %r" % (path, py, ref)
    return 1


RUNS = [
    ("compact_gasoline.yaml", "udds", {}, []),
    ("diesel_car.yaml", "hwfet", {"method": "forward"}, ["--method", "forward"]),
    ("bev_compact.yaml", "wltc3b", {}, []),
    ("compact_automatic.yaml", "us06", {"shift": "economy"}, ["--shift", "economy"]),
    ("compact_dct.yaml", "udds", {"start_stop": True, "fuel_model": "willans"}, ["--start-stop", "--fuel-model", "willans"]),
    ("prius_hybrid.yaml", "udds", {"controller": "ecms"}, ["--controller", "ecms"]),
    ("parallel_p2.yaml", "hwfet", {}, []),
]


@pytest.mark.parametrize("veh,cycle,kw,flags", RUNS, ids=[r[0] + "-" + r[1] for r in RUNS])
def test_run_equals_cli(veh, cycle, kw, flags):
    path = os.path.join(VEH, veh)
    ref = cli("run", path, "--cycle", cycle, "--json", *flags)
    r = ptsim.Vehicle.load(path).run(cycle, **kw)
    d = r.to_dict()
    # the whole object: the same key set at every level, and every value
    assert set(d) == set(ref), set(d) ^ set(ref)
    assert set(d["energy"]) == set(ref["energy"]) and set(d["tractive"]) == set(ref["tractive"])
    # the cycle's name is the argument given, as the CLI prints it
    assert same(d, ref) > 50
    assert r.fuel_l_per_100km == d["fuel_l_per_100km"] and r.energy.aero_j == d["energy"]["aero_j"]


def test_overrides_equal_cli():
    path = os.path.join(VEH, "compact_gasoline.yaml")
    sets = {"vehicle.mass_kg": 1500, "transmission.gear_ratios": [3.6, 2.1, 1.4, 1.0, 0.8]}
    ref = cli("run", path, "--cycle", "wltc3b", "--json", "--set", "vehicle.mass_kg=1500",
              "--set", "transmission.gear_ratios=[3.6,2.1,1.4,1,0.8]")
    same(ptsim.Vehicle.load(path, set=sets).run("wltc3b").to_dict(), ref)
    base = ptsim.Vehicle.load(path).run("wltc3b")
    assert base.fuel_kg != ref["fuel_kg"]  # the overrides changed the run


def test_from_dict_equals_file():
    yaml = pytest.importorskip("yaml")
    path = os.path.join(VEH, "diesel_car.yaml")
    with open(path) as f:
        d = yaml.safe_load(f)
    v = ptsim.Vehicle.from_dict(d, base_dir=VEH)
    same(v.run("udds").to_dict(), cli("run", path, "--cycle", "udds", "--json"))


def test_cycle_file_and_arrays_equal_cli(tmp_path):
    c = ptsim.cycles.load("udds")
    t, v = c.time_s, c.speed_mps
    f = tmp_path / "trip.csv"
    # a cycle of our own: UDDS slowed by 10 %, written in km/h as the CLI reads it
    with open(f, "w") as out:
        out.write("time_s,speed_kmh\n")
        for a, b in zip(t, v * 0.9 * 3.6):
            out.write("%r,%r\n" % (float(a), float(b)))
    path = os.path.join(VEH, "compact_gasoline.yaml")
    ref = cli("run", path, "--cycle", str(f), "--json")
    veh = ptsim.Vehicle.load(path)
    same(veh.run(str(f)).to_dict(), ref)
    arr = ptsim.cycles.load(time_s=t, speed_kmh=v * 0.9 * 3.6, name=str(f))
    r = veh.run(arr).to_dict()
    assert abs(r["fuel_kg"] - ref["fuel_kg"]) <= 1e-12 * ref["fuel_kg"]  # km/h through text and back: 1 ulp per sample


def test_cycles_list_and_stats():
    ref = cli("cycle", "list", "--json")["cycles"]
    assert ptsim.cycles.list() == [c["name"] for c in ref if c["name"] in ptsim.cycles.list()]
    assert len(ptsim.cycles.list()) == len(ref)
    c = ptsim.cycles.load("hwfet")
    s = c.stats()
    row = [x for x in ref if x["name"] == "hwfet"][0]
    assert s.duration_s == row["duration_s"] and s.distance_m / 1000.0 == row["distance_km"]
    assert c.time_s.dtype == np.float64 and c.time_s.shape == (len(c),) and c.speed_mps.shape == (len(c),)


def test_series_arrays():
    v = ptsim.Vehicle.load(os.path.join(VEH, "compact_gasoline.yaml"))
    r = v.run("udds", record=True)
    c = ptsim.cycles.load("udds")
    s = r.series
    assert len(s) == len(c) and s.time_s.shape == (len(c),)
    assert s.gear.dtype == np.int32 and s.speed_mps.dtype == np.float64
    assert np.array_equal(s.time_s, c.time_s)
    assert set(s.columns()) >= {"time_s", "speed_mps", "engine_speed_radps", "fuel_rate_kgps", "soc", "pedal"}
    # the fuel integrates to the summary's (trapezoid rule over the cycle's 1 s steps, 1 %)
    fuel = float(np.sum(0.5 * (s.fuel_rate_kgps[1:] + s.fuel_rate_kgps[:-1]) * np.diff(s.time_s)))
    assert abs(fuel - r.fuel_kg) < 0.01 * r.fuel_kg
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError):
            r.to_pandas()
    assert v.run("udds").series is None


def test_roadload_equals_cli():
    path = os.path.join(VEH, "diesel_car.yaml")
    v = ptsim.Vehicle.load(path)
    ref = cli("roadload", path, "--speed-kmh", "100", "--grade-pct", "3", "--json")
    d = v.roadload(speed_kmh=100, grade_pct=3).to_dict()
    assert set(d) == set(ref)
    same(d, ref)
    ref = cli("roadload", path, "--json")
    d = v.roadload().to_dict()
    assert set(d) == set(ref)
    same(d, ref)


@pytest.mark.parametrize("veh,kw,flags", [
    ("compact_gasoline.yaml", {}, []),
    ("diesel_car.yaml", {"mode": "cpp", "power_w": 60000}, ["--mode", "cpp", "--power-w", "60000"]),
    ("bev_compact.yaml", {"grade_pct": 2}, ["--grade-pct", "2"]),
    ("compact_automatic.yaml", {"shift": "best"}, ["--shift", "best"]),
])
def test_perf_equals_cli(veh, kw, flags):
    path = os.path.join(VEH, veh)
    ref = cli("perf", path, "--json", *flags)
    d = ptsim.Vehicle.load(path).perf(**kw).to_dict()
    assert same(d, ref) >= 20


def test_coastdown_fit_equals_cli(tmp_path):
    path = os.path.join(VEH, "compact_gasoline.yaml")
    v = ptsim.Vehicle.load(path)
    s = v.coastdown(from_kmh=110, to_kmh=15)
    assert s.time_s.shape == s.speed_mps.shape and len(s) > 20
    f = tmp_path / "cd.csv"
    with open(f, "w") as out:
        out.write("time_s,speed_mps\n")
        for a, b in zip(s.time_s, s.speed_mps):
            out.write("%r,%r\n" % (float(a), float(b)))
    mass = v.info.mass_kg * v.info.mass_factor_neutral
    ref = cli("coastdown", "--fit", str(f), "--mass-kg", repr(mass), "--json")
    d = ptsim.coastdown.fit(s.time_s, s.speed_mps, mass).to_dict()
    common = {k: d[k] for k in d if k in ref}
    assert len(common) >= 9
    same(common, ref)


def test_fastsim_run_equals_cli(tmp_path):
    ref_file = tmp_path / "corolla.yaml"
    subprocess.run([BIN, "import", "fastsim", DB, "--id", "1", "-o", str(ref_file)], check=True, capture_output=True)
    ref = cli("run", str(ref_file), "--cycle", "udds", "--model", "fastsim", "--json")
    v = ptsim.fastsim.import_vehicle(DB, 1)
    r = v.run("udds", model="fastsim").to_dict()
    r.pop("raw")
    assert same(r, ref) >= 25
    # the imported file runs on the native model too (its fuel map synthesised from the fastsim:
    # section), and Python and the CLI agree on it
    native_ref = cli("run", str(ref_file), "--cycle", "hwfet", "--json")
    native = v.run("hwfet")
    assert native.fuel_l_per_100km == native_ref["fuel_l_per_100km"] and native.fuel_kg > 0.0


def test_fastsim_batch_equals_cli():
    ref = cli("fastsim", "batch", DB, "--json", "--jobs", "2")
    b = ptsim.fastsim.batch(DB, jobs=2).to_dict()
    assert set(b) == set(ref)
    b.pop("wall_s")
    ref.pop("wall_s")  # the time of the runs, different each time
    assert b["runs"] == ref["runs"] == 3 * ref["simulated"] and b["runs"] > 100
    assert same(b, ref) > 1000


def test_errors_carry_the_cli_message():
    path = os.path.join(VEH, "compact_gasoline.yaml")
    p = cli("run", path, "--cycle", "udds", "--set", "vehicle.mass_kg=-5", ok=False)
    assert p.returncode == 2
    with pytest.raises(ptsim.Error) as e:
        ptsim.Vehicle.load(path, set={"vehicle.mass_kg": -5})
    assert str(e.value) == p.stderr.strip()
    assert e.value.field == "vehicle.mass_kg" and e.value.line == 1 and isinstance(e.value, ValueError)
    # a file with a mistake: file, line and column in the message and the attributes
    p = cli("check", os.path.join(SRC, "tests", "bad_input", "no_such_file.yaml"), ok=False)
    with pytest.raises(ptsim.Error) as e:
        ptsim.Vehicle.load(os.path.join(SRC, "tests", "bad_input", "no_such_file.yaml"))
    assert p.returncode == 2 and str(e.value) == p.stderr.strip().removeprefix("ptsim: ")
    p = cli("run", path, "--cycle", "no_such_cycle", ok=False)
    with pytest.raises(ptsim.Error) as e:
        ptsim.cycles.load("no_such_cycle")
    assert p.returncode == 2 and str(e.value) == p.stderr.strip().removeprefix("ptsim: ")
    with pytest.raises(ptsim.Error) as e:
        ptsim.Vehicle.load(path).run("udds", method="sideways")
    assert e.value.field == "method"


def test_bad_file_location(tmp_path):
    src = open(os.path.join(VEH, "compact_gasoline.yaml")).read()
    bad = tmp_path / "bad.yaml"
    bad.write_text(src.replace("mass_kg:", "mass_kgg:", 1))
    p = cli("check", str(bad), ok=False)
    with pytest.raises(ptsim.Error) as e:
        ptsim.Vehicle.load(str(bad))
    assert p.returncode == 2 and str(e.value) == p.stderr.strip()
    assert e.value.file == str(bad) and e.value.line > 0 and e.value.column > 0 and e.value.field


def test_threads_equal_serial():
    vs = [ptsim.Vehicle.load(os.path.join(VEH, f)) for f in ("compact_gasoline.yaml", "bev_compact.yaml")]
    jobs = [(v, c, m) for v in vs for c in ("udds", "hwfet", "wltc3b") for m in ("backward", "forward")]
    serial = [v.run(c, method=m).to_dict() for v, c, m in jobs]
    out = [None] * (4 * len(jobs))

    def work(k):
        v, c, m = jobs[k % len(jobs)]
        out[k] = v.run(c, method=m).to_dict()
    ths = [threading.Thread(target=work, args=(k,)) for k in range(len(out))]
    for t in ths:
        t.start()
    for t in ths:
        t.join()
    for k, d in enumerate(out):
        assert json.dumps(d, sort_keys=True) == json.dumps(serial[k % len(jobs)], sort_keys=True)


def test_example_script_runs(tmp_path):
    ex = os.path.join(SRC, "examples", "python", "quickstart.py")
    p = subprocess.run([os.sys.executable, ex], capture_output=True, text=True, cwd=tmp_path,
                       env=dict(os.environ, PTSIM_SOURCE_DIR=SRC,
                                PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(ptsim.__file__)))))
    assert p.returncode == 0, p.stderr
    assert "fleet:" in p.stdout and "L/100km" in p.stdout


def test_pip_install_offline(tmp_path):
    """The documented offline install (docs/python.md) builds a working package: pip on a copy
    of python/ (pip builds in the folder it is given), against this build's library."""
    import shutil
    build = os.path.dirname(os.path.abspath(BIN))
    src = tmp_path / "python"
    shutil.copytree(os.path.join(SRC, "python"), src, ignore=shutil.ignore_patterns("build", "*.egg-info", "*.so"))
    target = tmp_path / "site"
    p = subprocess.run([os.sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-deps",
                        "--target", str(target), str(src)], capture_output=True, text=True,
                       env=dict(os.environ, PTSIM_BUILD_DIR=build))
    assert p.returncode == 0, p.stdout + p.stderr
    code = ("import ptsim, sys; assert ptsim.__file__.startswith(sys.argv[1]), ptsim.__file__; "
            "print(repr(ptsim.Vehicle.load(sys.argv[2]).run('udds').fuel_kg))")
    car = os.path.join(VEH, "compact_gasoline.yaml")
    env = dict(os.environ, PYTHONPATH=str(target))
    p = subprocess.run([os.sys.executable, "-c", code, str(target), car], capture_output=True, text=True, env=env,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert float(p.stdout) == cli("run", car, "--cycle", "udds", "--json")["fuel_kg"]


def test_with_values_equals_set():
    path = os.path.join(VEH, "compact_gasoline.yaml")
    base = ptsim.Vehicle.load(path)
    ref = cli("run", path, "--cycle", "udds", "--json", "--set", "vehicle.mass_kg=1450",
              "--set", "transmission.final_drive_ratio=3.9")
    v = base.with_values({"vehicle.mass_kg": 1450, "transmission.final_drive_ratio": 3.9})
    assert same(v.run("udds").to_dict(), ref) > 50
    assert base.run("udds").fuel_kg != ref["fuel_kg"]  # the base is unchanged
    # one element of a list key (the CLI's --set takes whole lists)
    top, ref_perf = base.with_values({"transmission.gear_ratios[4]": 0.6}).perf(), base.perf()
    assert top.v_max_by_gear_kmh[4] != ref_perf.v_max_by_gear_kmh[4]
    assert list(top.v_max_by_gear_kmh[:4]) == list(ref_perf.v_max_by_gear_kmh[:4])
    with pytest.raises(ptsim.Error) as e:
        base.with_values({"vehicle.mass_kgg": 1})
    assert e.value.field.startswith("vehicle.mass_kgg")
    p = cli("run", path, "--cycle", "udds", "--set", "vehicle.mass_kg=-1", ok=False)
    with pytest.raises(ptsim.Error) as e:
        base.with_values({"vehicle.mass_kg": -1})
    assert e.value.field == "vehicle.mass_kg" and p.returncode == 2 and e.value.field in p.stderr


def test_fastsim_series_equal_cli(tmp_path):
    """The FASTSim model's steps equal the CLI's fastsim_timeseries.csv (printed with 9
    significant digits there: the tolerance is that rounding, 5e-9 relative)."""
    ref_file = tmp_path / "corolla.yaml"
    subprocess.run([BIN, "import", "fastsim", DB, "--id", "1", "-o", str(ref_file)], check=True, capture_output=True)
    subprocess.run([BIN, "fastsim", "run", str(ref_file), "--cycle", "udds", "--out", str(tmp_path / "o")], check=True,
                   capture_output=True)
    ref = np.genfromtxt(tmp_path / "o" / "fastsim_timeseries.csv", delimiter=",", names=True)
    r = ptsim.fastsim.import_vehicle(DB, 1).run("udds", model="fastsim", record=True)
    s = r.series
    assert len(s) == len(ref) == len(ptsim.cycles.load("udds")) - 1
    for mine, theirs in (("speed_mps", "speed_mps"), ("fc_out_w", "engine_out_w"), ("fc_in_w", "fuel_power_w"),
                         ("friction_brake_w", "friction_brake_w"), ("drag_w", "aero_w")):
        assert np.allclose(s[mine], ref[theirs], rtol=5e-9, atol=1e-6), mine
    # the fuel power integrates to the run's fuel energy
    assert abs(float(np.sum(s.fc_in_w * s.dt_s)) - r.energy.fuel_j) <= 1e-9 * r.energy.fuel_j
