"""bench_python.py BUILD_DIR - the Python package's overhead (run by `make bench` through
bench/run.sh; never by the tests).

  1. one UDDS run of the compact car (native, backward, map; the run bench_run times): the C
     run alone (pt_drive_run timed in C, in this process), the extension's call, the API's
     Vehicle.run, and Vehicle.run with one figure read (the lazy key table built); the
     overhead is each median minus the C median (target <= 10 us for Vehicle.run);
  2. a Python loop of 10 000 runs, each with a changed parameter (vehicle.mass_kg, through
     Vehicle.with_values: a new model from the def, its run set-up, the run; target <= 1 s).

Prints medians (min, max) and a checksum, as the C benchmarks do. The machine is shared:
quote medians as noisy."""
import os
import statistics
import sys
import time

build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build")
sys.path.insert(0, os.path.join(build, "python"))
import ptsim  # noqa: E402

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CAR = os.path.join(SRC, "data", "vehicles", "compact_gasoline.yaml")


def report(name, samples, unit="us", scale=1e6, checksum=0.0):
    med = statistics.median(samples)
    print("%-44s median %10.3f %s  (min %.3f, max %.3f)  checksum %.10g"
          % (name, med * scale, unit, min(samples) * scale, max(samples) * scale, checksum))
    sys.stdout.flush()
    return med


def timed(fn, n):
    out = []
    pc = time.perf_counter
    for _ in range(n):
        t0 = pc()
        fn()
        out.append(pc() - t0)
    return out


def main():
    car = ptsim.Vehicle.load(CAR)
    cyc = ptsim.cycles.load("udds")
    drive = car.drive()
    n = 2000
    for _ in range(200):  # warm caches and the drive cache
        car.run(cyc)
    c = report("udds conventional: C run alone (in process)", list(drive._time_runs(cyc._c, n)))
    ext = report("  extension call Drive.run", timed(lambda: drive.run(cyc._c), n))
    api = report("  Vehicle.run(cycle)", timed(lambda: car.run(cyc), n))
    fig = report("  Vehicle.run(cycle).fuel_l_per_100km", timed(lambda: car.run(cyc).fuel_l_per_100km, n),
                 checksum=car.run(cyc).fuel_l_per_100km)
    print("%-44s %10.3f us (extension %.3f us, with the keys built %.3f us); target <= 10 us"
          % ("  overhead of Vehicle.run beyond the C run", (api - c) * 1e6, (ext - c) * 1e6, (fig - c) * 1e6))
    # the parameter study: 10 000 designs, each a new model
    walls, cpus = [], []
    total = 0.0
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        s = 0.0
        for i in range(10000):
            s += car.with_values({"vehicle.mass_kg": 1000.0 + 0.05 * i}).run(cyc).fuel_kg
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
        total = s
    report("10 000 runs, mass changed each (with_values)", walls, "s", 1.0, total)
    report("  same, process CPU time", cpus, "s", 1.0, total)


if __name__ == "__main__":
    main()
