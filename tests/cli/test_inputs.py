#!/usr/bin/env python3
"""Inputs that parse but are suspect or impossible, checked on the real ptsim binary where the
bad-input corpus (one stderr line, exit 2) cannot express the case: a warning that lets the
command go on, and the FASTSim importer's rows made in the test.

usage: test_inputs.py PTSIM   (PTSIM_SOURCE_DIR in the environment names the source tree)
Prints "N passed, N failed".
"""
import csv
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clitest  # noqa: E402

PTSIM = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "ptsim"
SRC = os.environ.get("PTSIM_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BASE = os.path.join(SRC, "tests", "bad_input", "files", "base_ok.yaml")

ENV = clitest.test_env(SRC)

TALLY = clitest.Tally()
check = TALLY.check


def run(*args, cwd=None):
    return clitest.run_ptsim(PTSIM, ENV, *args, cwd=cwd)


def test_gear_order_warning(tmp):
    """Gear ratios that do not descend: one warning line at the ratio, and the command still runs."""
    with open(BASE) as f:
        text = f.read()
    bad = os.path.join(tmp, "gears_up.yaml")
    with open(bad, "w") as f:
        f.write(text.replace("[3.5, 2.1, 1.4, 1.0, 0.8]", "[3.5, 2.1, 2.4, 1.0, 0.8]"))
    for args in (["check", bad], ["perf", bad, "--json"]):
        rc, out, err = run(*args)
        lines = err.splitlines()
        check(rc == 0 and out != "", "%s: a non-descending gearbox still runs (rc %d)" % (args[0], rc))
        check(len(lines) == 1 and re.fullmatch(
            r".*gears_up\.yaml:12:27: transmission\.gear_ratios\[2\]: warning: gear ratios do not descend from first "
            r"gear to top gear; the command goes on \(got 2\.4, expected below the previous ratio\)", lines[0]) is not None,
            "%s: one warning line naming the ratio (got %r)" % (args[0], err))
    rc, out, err = run("check", BASE)
    check(rc == 0 and err == "", "descending ratios: no warning (got %r)" % err)


DB = os.path.join(SRC, "data", "vehicles", "fastsim", "FASTSim_py_veh_db.csv")


def one_row_db(tmp, name, column, value):
    """The database's header and its first row (Selection 1) with one cell replaced."""
    with open(DB, newline="") as f:
        rows = list(csv.reader(f))
    header, row = rows[0], list(rows[1])
    row[header.index(column)] = value
    path = os.path.join(tmp, name + ".csv")
    with open(path, "w", newline="") as f:
        csv.writer(f).writerows([header, row])
    return path, header.index(column) + 1


def test_import_rows(tmp):
    """A row that converts to no valid vehicle is refused at import, at its cell, and nothing is written."""
    cases = [("drag", "dragCoef", "-5", r"must be positive \(got -5, expected > 0\); this row makes no valid "
              r"vehicle \(vehicle\.drag_coefficient\)"),
             ("radius", "wheelRadiusM", "0", r"must be positive \(got 0, expected > 0\); this row makes no valid "
              r"vehicle \(tyres\.rolling_radius_m\)"),
             ("fc", "maxFuelConvKw", "1e308", r"must be a finite number \(got 1e308, expected finite\); this row "
              r"makes no valid vehicle \(engine\.full_load_torque\.torque_nm\[0\]\)")]
    for name, column, value, reason in cases:
        db, col = one_row_db(tmp, name, column, value)
        out = os.path.join(tmp, name + ".yaml")
        rc, so, err = run("import", "fastsim", db, "--id", "1", "-o", out)
        lines = err.splitlines()
        check(rc == 2 and so == "" and not os.path.exists(out), "import %s=%s: exit 2, no file (rc %d)" % (column, value, rc))
        check(len(lines) == 1 and re.fullmatch(re.escape(db) + r":2:%d: %s: %s" % (col, column, reason), lines[0]) is not None,
              "import %s=%s: one line at row 2, column %d (got %r)" % (column, value, col, err))
    db, _ = one_row_db(tmp, "good", "dragCoef", "0.3")
    good = os.path.join(tmp, "good.yaml")
    rc, so, err = run("import", "fastsim", db, "--id", "1", "-o", good)
    check(rc == 0 and os.path.exists(good), "a valid row still imports (rc %d, %r)" % (rc, err))
    return good


def test_check_fastsim(tmp, good):
    """check refuses a fastsim: section that run --model fastsim refuses, with the same line."""
    with open(good) as f:
        text = f.read()
    check(re.search(r"^  alt_eff: 1$", text, re.M) is not None, "the imported file has fastsim.alt_eff: 1")
    bad = os.path.join(tmp, "bad_fastsim.yaml")
    with open(bad, "w") as f:
        f.write(re.sub(r"^  alt_eff: 1$", "  alt_eff: 0", text, flags=re.M))
    rc_c, out_c, err_c = run("check", bad)
    rc_r, out_r, err_r = run("run", bad, "--cycle", "udds", "--model", "fastsim")
    check(rc_c == 2 and out_c == "" and re.fullmatch(r".*bad_fastsim\.yaml:\d+:12: fastsim\.alt_eff: out of range "
                                                   r"\(got 0, expected 0 < value <= 1\)\n", err_c) is not None,
          "check: fastsim.alt_eff 0 refused (rc %d, %r)" % (rc_c, err_c))
    check(rc_r == 2 and err_r == err_c, "check and run --model fastsim give the same line (%r vs %r)" % (err_c, err_r))
    rc, out, err = run("check", good)
    check(rc == 0 and err == "", "the valid imported file passes check (%r)" % err)


def main():
    with tempfile.TemporaryDirectory(prefix="ptsim_inputs_") as tmp:
        test_gear_order_warning(tmp)
        good = test_import_rows(tmp)
        test_check_fastsim(tmp, good)
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
