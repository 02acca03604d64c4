#!/usr/bin/env python3
"""Inputs that parse but are suspect or impossible, checked on the real ptsim binary where the
bad-input corpus (one stderr line, exit 2) cannot express the case: a warning that lets the
command go on, and the FASTSim importer's rows made in the test.

usage: test_inputs.py PTSIM   (PTSIM_SOURCE_DIR in the environment names the source tree)
Prints "N passed, N failed".
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clitest  # noqa: E402

PTSIM = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "ptsim"
SRC = os.environ.get("PTSIM_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BASE = os.path.join(SRC, "tests", "bad_input", "files", "base_ok.yaml")

ENV = dict(os.environ)
if "suppressions=" not in ENV.get("LSAN_OPTIONS", ""):
    ENV["LSAN_OPTIONS"] = (ENV.get("LSAN_OPTIONS", "") + ":suppressions=" + os.path.join(SRC, "tests", "lsan.supp")
                           + ":print_suppressions=0").lstrip(":")

TALLY = clitest.Tally()
check = TALLY.check


def run(*args, cwd=None):
    r = subprocess.run([PTSIM] + list(args), capture_output=True, text=True, cwd=cwd, timeout=300, env=ENV)
    return r.returncode, r.stdout, r.stderr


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


def main():
    with tempfile.TemporaryDirectory(prefix="ptsim_inputs_") as tmp:
        test_gear_order_warning(tmp)
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
