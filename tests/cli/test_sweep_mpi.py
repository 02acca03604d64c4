#!/usr/bin/env python3
"""`mpirun -np N ptsim sweep`: the designs split over 2 and 3 ranks (with 1 and 2 threads each)
give exactly the rows of the threaded run; a run stopped after 2 chunks under MPI resumes to the
same rows; bad input under mpirun gives ptsim's one line once (rank 0 speaks) and exit code 2,
with no database; and ptsim itself does not load Open MPI (its libraries are not among the
binary's, and an ordinary sweep maps no libmpi). `ctest -R mpi` runs this file."""
import os, shutil, sqlite3, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, test_env

ptsim = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
env = test_env(src)
# Open MPI keeps allocations for the life of the process; under the sanitizer build they are
# not ptsim's leaks
env["ASAN_OPTIONS"] = (env.get("ASAN_OPTIONS", "") + ":detect_leaks=0").lstrip(":")
t = Tally()
check = t.check
mpirun = shutil.which("mpirun")
if not check(mpirun is not None, "mpirun is installed (scripts/deps.sh test installs openmpi-bin)"):
    sys.exit(t.summary())
tmp = tempfile.mkdtemp(prefix="ptsim_mpi_")
veh = os.path.join(src, "data", "vehicles", "compact_gasoline.yaml")
spec = os.path.join(tmp, "spec.yaml")
with open(spec, "w") as f:
    f.write(f"""vehicle: {veh}
parameters:
  vehicle.mass_kg: [1150, 1300, -1]
  transmission.final_drive_ratio: {{from: 3.4, to: 4.2, steps: 3}}
analyses: [{{cycle: udds}}, {{type: perf}}]
outputs: [fuel_l_per_100km, t_0_100_kmh_s, v_max_kmh]
chunk: 2
""")


def mpi(n, *args, extra=None):
    cmd = [mpirun, "--oversubscribe", "--allow-run-as-root", "-np", str(n)]
    for k, v in (extra or {}).items():
        cmd += ["-x", "%s=%s" % (k, v)]
    r = subprocess.run(cmd + [ptsim] + list(args), capture_output=True, text=True, timeout=600, env=env)
    return r.returncode, r.stdout, r.stderr


def rows(db):
    c = sqlite3.connect(db)
    r = c.execute("SELECT * FROM results ORDER BY design, analysis").fetchall()
    c.close()
    return r


ref = os.path.join(tmp, "threads.sqlite")
r = subprocess.run([ptsim, "sweep", spec, "--out", ref, "--jobs", "2"], capture_output=True, text=True, env=env)
check(r.returncode == 0, "threaded reference: " + r.stderr)
want = rows(ref)
check(len(want) == 18 and sum(1 for x in want if x[4] == "failed") == 6, "18 rows, the negative mass failed: %d" % len(want))
for n, jobs in ((2, "1"), (3, "2")):
    db = os.path.join(tmp, "mpi%d.sqlite" % n)
    rc, out, err = mpi(n, "sweep", spec, "--out", db, "--jobs", jobs, "--json")
    check(rc == 0 and '"ranks":\t%d' % n in out, "%d ranks run: %s %s" % (n, out, err))
    check(out.count('"database"') == 1, "one report (rank 0's)")
    check(os.path.exists(db) and rows(db) == want, "%d ranks x %s threads = the threaded rows" % (n, jobs))

# stopped under MPI after 2 chunks, resumed under MPI
db = os.path.join(tmp, "stopped.sqlite")
rc, out, err = mpi(2, "sweep", spec, "--out", db, "--json", extra={"PTSIM_SWEEP_STOP_AFTER": "2"})
check(rc == 0 and '"stopped":\ttrue' in out and os.path.exists(db + ".partial") and not os.path.exists(db),
      "stopped under MPI: %s %s" % (out, err))
check(len(rows(db + ".partial")) == 2 * 2 * 2, "whole chunks only in the partial database")
rc, out, err = mpi(3, "sweep", spec, "--out", db, "--json")
check(rc == 0 and '"chunks_before":\t2' in out and rows(db) == want, "resumed under MPI = the threaded rows: %s %s" % (out, err))

# bad input: ptsim's message once, exit 2, nothing written
nowrite = os.path.join(spec, "results.sqlite")  # a folder that is a file: not writable, even for root
rc, out, err = mpi(2, "sweep", spec, "--out", nowrite)
lines = [l for l in err.splitlines() if "ptsim" in l and "cannot write" in l]
check(rc == 2 and len(lines) == 1, "an MPI run without a writable output: exit 2, one ptsim line: rc %d %r" % (rc, err))
bad = os.path.join(tmp, "bad.yaml")
with open(bad, "w") as f:
    f.write(open(spec).read().replace("vehicle.mass_kg", "vehicle.mass_gk"))
rc, out, err = mpi(2, "sweep", bad, "--out", os.path.join(tmp, "bad.sqlite"))
lines = [l for l in err.splitlines() if "unknown key" in l]
check(rc == 2 and len(lines) == 1 and lines[0].startswith(bad + ":3:3:"), "bad spec under MPI: %r" % err)
check(not any(n.startswith("bad.sqlite") for n in os.listdir(tmp)), "no database for bad input")

# the ordinary binary does not load Open MPI
ldd = subprocess.run(["ldd", ptsim], capture_output=True, text=True).stdout
check("libmpi" not in ldd, "ptsim does not link libmpi")
e = dict(env)
e["LD_DEBUG"] = "libs"
r = subprocess.run([ptsim, "sweep", spec, "--out", os.path.join(tmp, "plain.sqlite")], capture_output=True, text=True, env=e)
check(r.returncode == 0 and "libmpi" not in r.stderr, "an ordinary sweep loads no libmpi")

shutil.rmtree(tmp)
sys.exit(t.summary())
