#!/usr/bin/env python3
"""What an output is when a command fails: the --out files of a command are one output set,
complete or absent, and nothing else is touched (docs/testing.md, "What an output is when a
command fails").

usage: test_outputs.py PTSIM   (PTSIM_SOURCE_DIR in the environment names the source tree)

Cases:
- write faults: PTSIM_FAIL_WRITE=k (the output layer's test hook) fails the k-th write, fsync,
  close or rename with ENOSPC; for cycle stats, run and perf, every k from 1 until the command
  succeeds: exit 1, one line on stderr, and the output directory exactly as before (files that
  existed keep their old content, new ones are absent, no temporary left);
- --json with --out: for every k until the command succeeds, the k-th output operation failing
  (the commit's renames and directory fsync included) leaves stdout empty: the JSON is printed
  only after the set is committed (roadload, engine cycle and kinematics, coastdown printed it
  first);
- a real full disk and a file system without free inodes (a small tmpfs; skipped with a message
  where mounting is not permitted): exit 1, one line, no PLplot abort, nothing of the set left;
- symlinks planted at the names of the old temporaries (".NAME.tmp.PID") and at final names are
  never followed;
- --out never replaces an input (same device and inode, any spelling), the map files a vehicle
  or engine file names included: exit 2, one line;
- import fastsim -o: a FIFO is written in place, /dev/full fails cleanly and stays a device, a
  directory and the database itself are refused, -o - is stdout.
Prints "N passed, N failed".
"""
import concurrent.futures
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import threading

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clitest  # noqa: E402

PTSIM = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "ptsim"
SRC = os.environ.get("PTSIM_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
VEHICLE = os.path.join(SRC, "data", "vehicles", "compact_gasoline.yaml")
DB = os.path.join(SRC, "data", "vehicles", "fastsim", "FASTSim_py_veh_db.csv")
UDDS = os.path.join(SRC, "data", "cycles", "udds.csv")

ENV = dict(os.environ)
if "suppressions=" not in ENV.get("LSAN_OPTIONS", ""):
    ENV["LSAN_OPTIONS"] = (ENV.get("LSAN_OPTIONS", "") + ":suppressions=" + os.path.join(SRC, "tests", "lsan.supp") + ":print_suppressions=0").lstrip(":")
ENV.pop("PTSIM_FAIL_WRITE", None)



TALLY = clitest.Tally()
check = TALLY.check


def run(*args, fail_at=None, cwd=None, preexec=None):
    env = dict(ENV)
    if fail_at is not None:
        env["PTSIM_FAIL_WRITE"] = str(fail_at)
    r = subprocess.run([PTSIM] + list(args), capture_output=True, text=True, cwd=cwd, timeout=300, env=env,
                       preexec_fn=preexec)
    return r.returncode, r.stdout, r.stderr


def snapshot(d):
    """{name: bytes} of every entry in d (hidden ones too), or {} when d does not exist."""
    if not os.path.isdir(d):
        return {}
    out = {}
    for n in os.listdir(d):
        p = os.path.join(d, n)
        out[n] = open(p, "rb").read() if os.path.isfile(p) and not os.path.islink(p) else ("<%o>" % os.lstat(p).st_mode)
    return out


# the three commands of the sweep; perf is shortened (--t-max-s) and run takes a short cycle to
# keep the sweep quick
COMMANDS = {
    "cycle stats": ["cycle", "stats", "udds"],
    "run": ["run", VEHICLE, "--cycle", "ece15"],
    "perf": ["perf", VEHICLE, "--t-max-s", "10"],
}


def faulty_run(args, names, base, k):
    """One run with the k-th output operation failing, into its own directory where half of the
    set's names exist beforehand with other content. Returns (k, rc, stderr, before, after)."""
    out = os.path.join(base, "k%d" % k)
    os.makedirs(out)
    for n in names[::2]:
        with open(os.path.join(out, n), "wb") as f:
            f.write(b"old " + n.encode())
    before = snapshot(out)
    rc, _, err = run(*args, "--out", out, fail_at=k)
    after = snapshot(out)
    shutil.rmtree(out)
    return k, rc, err, before, after


def test_fault_sweep(tmp):
    for label, args in COMMANDS.items():
        ref = os.path.join(tmp, "ref_" + label.replace(" ", "_"))
        rc, _, err = run(*args, "--out", ref)
        names = sorted(os.listdir(ref)) if rc == 0 else []
        if not check(rc == 0 and len(names) >= 3, "%s --out succeeds without faults (%d %r)" % (label, rc, err)):
            continue
        # k = 1, 2, ... in batches run side by side (the runs wait on fsync more than they compute)
        # until one succeeds: the hook is then past the command's last output operation
        base = os.path.join(tmp, "sweep_" + label.replace(" ", "_"))
        os.makedirs(base)
        results, k0, batch = {}, 1, 8
        with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
            while k0 < 1000 and not any(r[1] == 0 for r in results.values()):
                for r in pool.map(lambda k: faulty_run(args, names, base, k), range(k0, k0 + batch)):
                    results[r[0]] = r
                k0 += batch
        ok_k = min(k for k, r in results.items() if r[1] == 0) if any(r[1] == 0 for r in results.values()) else 1000
        bad = []
        for k in range(1, ok_k):
            _, rc, err, before, after = results[k]
            lines = err.splitlines()
            if rc != 1 or len(lines) != 1 or after != before or "No space left on device" not in err:
                changed = sorted(n for n in set(after) | set(before) if after.get(n) != before.get(n))
                bad.append("k=%d: rc %d, stderr %r, changed %s" % (k, rc, lines[:3], changed[:4]))
        check(not bad, "%s: each of the %d faults exits 1 with one line and leaves the directory as it was%s"
              % (label, ok_k - 1, (": " + "; ".join(bad[:3])) if bad else ""))
        # every file of the set is written, fsync'ed, closed and renamed: at least 4 checked steps each
        check(ok_k - 1 >= 4 * len(names), "%s: the sweep reached %d faults for %d files" % (label, ok_k - 1, len(names)))
        # the first k past the last operation: the set is complete, identical to a clean run
        _, rc, err, before, after = results[ok_k] if ok_k in results else (0, 1, "", {}, {})
        check(after == snapshot(ref) and not [n for n in after if n.startswith(".")],
              "%s: with the hook past the last operation the set is complete and identical to a clean run" % label)
        shutil.rmtree(base)


# commands whose JSON result was printed before their files were committed (roadload, engine
# cycle and kinematics, coastdown), and one that committed first all along (cycle stats)
JSON_COMMANDS = {
    "cycle stats": ["cycle", "stats", "udds"],
    "roadload": ["roadload", VEHICLE],
    "engine cycle": ["engine", "cycle", "--type", "otto", "--compression-ratio", "10"],
    "engine kinematics": ["engine", "kinematics", VEHICLE, "--speed-rpm", "3000"],
    "coastdown": ["coastdown", VEHICLE],
}


def test_json_after_commit(tmp):
    """--json with --out: the JSON goes to stdout only once every file is in place; for every k
    until the command succeeds, a failing k-th output operation leaves stdout empty."""
    for label, args in JSON_COMMANDS.items():
        base = os.path.join(tmp, "json_" + label.replace(" ", "_"))

        def one(k):
            out = os.path.join(base, "k%d" % k)
            rc, stdout, err = run(*args, "--json", "--out", out, fail_at=k)
            return k, rc, stdout, err

        results, k0, batch = {}, 1, 8
        with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
            while k0 < 1000 and not any(r[1] == 0 for r in results.values()):
                for r in pool.map(one, range(k0, k0 + batch)):
                    results[r[0]] = r
                k0 += batch
        ok = sorted(k for k, r in results.items() if r[1] == 0)
        if not check(ok, "%s --json --out: succeeds once the hook is past the last operation" % label):
            continue
        bad = ["k=%d: rc %d, %d bytes on stdout" % (k, results[k][1], len(results[k][2]))
               for k in range(1, ok[0]) if results[k][1] != 1 or results[k][2] != "" or len(results[k][3].splitlines()) != 1]
        check(not bad and ok[0] > 1, "%s --json --out: each of the %d faults (the commit's renames included) exits 1 "
              "with one line and prints nothing on stdout%s" % (label, ok[0] - 1, (": " + "; ".join(bad[:3])) if bad else ""))
        check(results[ok[0]][2].startswith("{"), "%s --json --out: the JSON is printed when the set is committed" % label)
        shutil.rmtree(base, ignore_errors=True)


def mount_tmpfs(path, options):
    os.makedirs(path, exist_ok=True)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", path], capture_output=True, text=True)
    return r.returncode == 0, r.stderr.strip()


def test_full_disk(tmp):
    cases = [("size=64k", "a 64 KiB file system"), ("size=1m,nr_inodes=3", "a file system without free inodes")]
    for options, what in cases:
        mnt = os.path.join(tmp, "mnt")
        ok, why = mount_tmpfs(mnt, options)
        if not ok:
            print("SKIP full-disk case (%s): cannot mount a tmpfs here (%s)" % (what, why or "not permitted"))
            continue
        try:
            for label, args in COMMANDS.items():
                out = os.path.join(mnt, "o_" + label.replace(" ", "_"))
                rc, stdout, err = run(*args, "--out", out)
                left = snapshot(out)
                check(rc == 1 and len(err.splitlines()) == 1 and "PLPLOT" not in err,
                      "%s on %s: exit 1 with one line, no PLplot abort (%d, %r)" % (label, what, rc, err))
                check(left == {}, "%s on %s: no file of the set is left (%s)" % (label, what, sorted(left)))
                shutil.rmtree(out, ignore_errors=True)
        finally:
            subprocess.run(["umount", mnt], capture_output=True)
            os.rmdir(mnt)


def test_symlinks(tmp):
    out = os.path.join(tmp, "links")
    os.makedirs(out)
    victim = os.path.join(tmp, "victim.txt")
    with open(victim, "wb") as f:
        f.write(b"do not touch\n")
    names = ["cycle.csv", "cycle_speed.svg", "cycle_speed.png"]

    def plant():  # in the child, before exec: the pid is the one ptsim will have
        for n in names:
            os.symlink(victim, os.path.join(out, ".%s.tmp.%d" % (n, os.getpid())))

    rc, _, err = run("cycle", "stats", "udds", "--out", out, preexec=plant)
    check(rc == 0, "cycle stats with symlinks planted at the old temporary names succeeds (%d %r)" % (rc, err))
    check(open(victim, "rb").read() == b"do not touch\n", "the symlinks' target is untouched")
    links = [n for n in os.listdir(out) if os.path.islink(os.path.join(out, n))]
    check(len(links) == 3, "the planted symlinks are left as they were (%s)" % links)
    for n in names:
        p = os.path.join(out, n)
        check(os.path.isfile(p) and not os.path.islink(p) and os.path.getsize(p) > 0, "%s is a complete regular file" % n)
    mode = stat.S_IMODE(os.stat(os.path.join(out, "cycle.csv")).st_mode)
    umask = os.umask(0)
    os.umask(umask)
    check(mode == 0o666 & ~umask, "an output has mode 0666 less the umask (got %o)" % mode)
    # a symlink at a final name is replaced, not followed
    for n in names:
        os.unlink(os.path.join(out, n))
        os.symlink(victim, os.path.join(out, n))
    rc, _, err = run("cycle", "stats", "udds", "--out", out)
    check(rc == 0 and open(victim, "rb").read() == b"do not touch\n" and not os.path.islink(os.path.join(out, "cycle.csv")),
          "symlinks at the final names are replaced by the outputs, their target untouched (%d %r)" % (rc, err))


def test_inputs(tmp):
    trip = os.path.join(tmp, "trip")
    os.makedirs(trip)
    cyc = os.path.join(trip, "cycle.csv")
    shutil.copy(UDDS, cyc)
    original = open(cyc, "rb").read()
    cases = [
        (["cycle", "stats", cyc, "--out", trip], "cycle stats trip/cycle.csv --out trip", trip),
        (["cycle", "stats", cyc, "--out", trip + "/./"], "the same directory spelled differently", trip),
    ]
    other = os.path.join(tmp, "elsewhere.csv")  # a hard link: another name, the same file
    os.link(cyc, other)
    cases.append((["cycle", "stats", other, "--out", trip], "an input reached by a hard link", trip))
    run_csv = os.path.join(trip, "run.csv")
    shutil.copy(UDDS, run_csv)
    cases.append((["run", VEHICLE, "--cycle", run_csv, "--out", trip], "run --cycle trip/run.csv --out trip", trip))
    # the vehicle file under an output's name (its map paths are relative: ../components)
    vtrip = os.path.join(tmp, "v", "trip")
    os.makedirs(vtrip)
    os.symlink(os.path.join(SRC, "data", "components"), os.path.join(tmp, "v", "components"))
    perf_csv = os.path.join(vtrip, "perf.csv")
    shutil.copy(VEHICLE, perf_csv)
    cases.append((["perf", perf_csv, "--t-max-s", "10", "--out", vtrip], "perf with the vehicle file at an output's name", vtrip))
    # map files named inside a vehicle file are inputs too: a fuel map at an output's name (run
    # writes run.csv, engine map torque_map.csv), loaded by the vehicle loader of run and by the
    # engine-file loader of the engine commands
    mtrip = os.path.join(tmp, "m", "trip")
    os.makedirs(mtrip)
    engines = os.path.join(SRC, "data", "components", "engines")
    for name in ("run.csv", "torque_map.csv"):
        shutil.copy(os.path.join(engines, "saturn_1l9_dohc_si_95kw.csv"), os.path.join(mtrip, name))
    vehicle_text = open(VEHICLE).read()
    for name, command in (("run.csv", ["run", "{v}", "--cycle", "ece15"]), ("torque_map.csv", ["engine", "map", "{v}"])):
        text = "".join(
            "  full_load_torque_file: %s\n" % os.path.join(engines, "saturn_1l9_dohc_si_95kw_wot.csv")
            if line.startswith("  full_load_torque_file:") else
            "  fuel_map_file: trip/%s\n" % name if line.startswith("  fuel_map_file:") else line
            for line in vehicle_text.splitlines(keepends=True))
        v = os.path.join(tmp, "m", "map_" + name.replace(".csv", ".yaml"))
        with open(v, "w") as f:
            f.write(text)
        args = [a.replace("{v}", v) for a in command] + ["--out", mtrip]
        cases.append((args, "%s with the vehicle's fuel map at trip/%s --out trip" % (command[0] if command[0] == "run" else "engine map", name), mtrip))
    for args, what, d in cases:
        before = snapshot(d)
        rc, out, err = run(*args)
        check(rc == 2 and len(err.splitlines()) == 1 and "input" in err,
              "%s: refused with exit 2 and one line (%d, %r)" % (what, rc, err))
        check(snapshot(d) == before, "%s: the directory is untouched" % what)
    check(open(cyc, "rb").read() == original, "the input cycle file is unchanged")
    elsewhere = os.path.join(tmp, "fresh")
    rc, _, err = run("cycle", "stats", cyc, "--out", elsewhere)
    check(rc == 0 and os.path.isfile(os.path.join(elsewhere, "cycle.csv")), "another --out directory is fine (%d %r)" % (rc, err))
    # a file of the same name that is not an input is an old output: it is replaced
    rc, _, err = run("cycle", "stats", UDDS, "--out", trip)
    check(rc == 0 and open(cyc, "rb").read() != original,
          "the same name in --out that is not an input is replaced (%d %r)" % (rc, err))


def test_import_outputs(tmp):
    rc, ref, err = run("import", "fastsim", DB, "--id", "1")
    if not check(rc == 0 and len(ref) > 100, "import to stdout works (%d %r)" % (rc, err)):
        return
    # -o - is stdout
    rc, out, err = run("import", "fastsim", DB, "--id", "1", "-o", "-")
    check(rc == 0 and out == ref, "-o - writes the vehicle file on stdout (%d %r)" % (rc, err))
    # a FIFO is opened and written, never replaced
    fifo = os.path.join(tmp, "vehicle.fifo")
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(open(fifo, "r").read()))
    reader.start()
    rc, out, err = run("import", "fastsim", DB, "--id", "1", "-o", fifo)
    reader.join(30)
    check(rc == 0 and got == [ref], "-o FIFO: the vehicle file goes through the FIFO (%d %r)" % (rc, err))
    check(stat.S_ISFIFO(os.lstat(fifo).st_mode), "-o FIFO: the FIFO is still a FIFO")
    check(not [n for n in os.listdir(tmp) if n.startswith(".vehicle.fifo")], "-o FIFO: no temporary beside it")
    # a full device fails cleanly and stays a device
    if os.path.exists("/dev/full") and os.access("/dev/full", os.W_OK):
        rc, out, err = run("import", "fastsim", DB, "--id", "1", "-o", "/dev/full")
        check(rc == 1 and len(err.splitlines()) == 1 and stat.S_ISCHR(os.stat("/dev/full").st_mode),
              "-o /dev/full: exit 1, one line, still a character device (%d %r)" % (rc, err))
    # a directory and the database itself are refused
    d = os.path.join(tmp, "a_dir")
    os.makedirs(d)
    rc, out, err = run("import", "fastsim", DB, "--id", "1", "-o", d)
    check(rc == 2 and len(err.splitlines()) == 1 and os.listdir(d) == [], "-o DIR: refused with exit 2 (%d %r)" % (rc, err))
    db = os.path.join(tmp, "db.csv")
    shutil.copy(DB, db)
    original = open(db, "rb").read()
    rc, out, err = run("import", "fastsim", db, "--id", "1", "-o", db)
    check(rc == 2 and len(err.splitlines()) == 1 and open(db, "rb").read() == original,
          "-o DB.csv (the input): refused with exit 2, the database unchanged (%d %r)" % (rc, err))
    # a regular file is replaced atomically, as before
    reg = os.path.join(tmp, "v.yaml")
    with open(reg, "w") as f:
        f.write("old\n")
    rc, out, err = run("import", "fastsim", DB, "--id", "1", "-o", reg)
    check(rc == 0 and open(reg).read() == ref, "-o FILE: the file is replaced by the vehicle file (%d %r)" % (rc, err))


def main():
    with tempfile.TemporaryDirectory(prefix="ptsim_outputs_") as tmp:
        test_fault_sweep(tmp)
        test_json_after_commit(tmp)
        test_full_disk(tmp)
        test_symlinks(tmp)
        test_inputs(tmp)
        test_import_outputs(tmp)
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
