"""quickstart.py - ptsim from Python, notebook style: load a vehicle, run a cycle, look at the
time series, a parameter study, performance, and the FASTSim fleet. Run from anywhere:

    PYTHONPATH=build/python python3 examples/python/quickstart.py

(tests/python/test_ptsim.py runs it, so it stays working.)"""
import os

import numpy as np

import ptsim

SRC = os.environ.get("PTSIM_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
CAR = os.path.join(SRC, "data", "vehicles", "compact_gasoline.yaml")
DB = os.path.join(SRC, "data", "vehicles", "fastsim", "FASTSim_py_veh_db.csv")

# %% load a vehicle and drive it over a cycle: the result's names are `ptsim run --json`'s keys
car = ptsim.Vehicle.load(CAR)
r = car.run("wltc3b", record=True)
print("%s over WLTC 3b: %.2f L/100km, %.0f g CO2/km, largest trace miss %.2f m/s"
      % (car.name, r.fuel_l_per_100km, r.co2_g_per_km, r.trace_miss_max_mps))
print("where the fuel energy went: aero %.0f kJ, rolling %.0f kJ, brakes %.0f kJ, engine loss %.0f kJ"
      % (r.energy.aero_j / 1e3, r.energy.rolling_j / 1e3, r.energy.braking_j / 1e3, r.energy.engine_loss_j / 1e3))

# %% the time series are NumPy arrays (SI units)
s = r.series
busy = s.engine_speed_radps * 30 / np.pi
print("engine speed: mean %.0f rpm while running, top gear used %d" % (busy[busy > 0].mean(), s.gear.max()))

# %% a parameter study: fuel against mass and final drive (each Vehicle is one model)
print("mass_kg  final_drive  L/100km")
for mass in (1100, 1300, 1500):
    for fd in (3.6, 4.1):
        v = ptsim.Vehicle.load(CAR, set={"vehicle.mass_kg": mass, "transmission.final_drive_ratio": fd})
        print("%7d  %11.2f  %7.3f" % (mass, fd, v.run("udds").fuel_l_per_100km))

# %% performance and road load
p = car.perf()
print("0-100 km/h %.1f s, top speed %.0f km/h, gradeability %.0f %%" % (p.t_0_100_kmh_s, p.v_max_kmh, p.gradeability_pct))
print("road load at 100 km/h: %.0f N" % car.roadload(speed_kmh=100).total_n)

# %% FASTSim: one vehicle of the database, then the whole fleet in one call (threads)
corolla = ptsim.fastsim.import_vehicle(DB, 1)
f = corolla.run("udds", model="fastsim")
print("%s, FASTSim model: %.1f mpgge on UDDS" % (corolla.name, f.mpgge))
fleet = ptsim.fastsim.batch(DB, jobs=2)
best = max((x for x in fleet.results if x["cycle"] == "udds" and x["mpgge"] > 0), key=lambda x: x["mpgge"])
print("fleet: %d vehicles, %d runs in %.3f s; best on UDDS: %s (%.0f mpgge)"
      % (fleet.vehicles, fleet.runs, fleet.wall_s, best["name"], best["mpgge"]))
