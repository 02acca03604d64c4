#!/usr/bin/env python3
"""Inputs that parse but are suspect or impossible, checked on the real ptsim binary where the
bad-input corpus (one stderr line, exit 2) cannot express the case: a warning that lets the
command go on, the FASTSim importer's rows made in the test, and names, file names and keys
carrying terminal escapes, CR/LF, C1 controls and bidi overrides, which text output and
messages print escaped (never raw, always on their one line).

usage: test_inputs.py PTSIM   (PTSIM_SOURCE_DIR in the environment names the source tree)
Prints "N passed, N failed".
"""
import csv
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


# what must not reach a terminal raw from an input: C0 controls but the line feed that ends a
# line (ESC, CR, tab among them), DEL, C1 controls, bidi marks, embeddings, overrides and isolates,
# the line and paragraph separators
UNSAFE = re.compile("[\x00-\x09\x0b-\x1f\x7f-\x9f\u061c\u200e\u200f\u2028-\u202e\u2066-\u2069]")
EVIL = "a\x1b[31m\r\nb\u202ec\u2066\x85d"  # colour escape, CR LF, an override, an isolate, NEL


def run_bytes(*args):
    r = subprocess.run([PTSIM] + list(args), capture_output=True, timeout=300, env=ENV)
    return r.returncode, r.stdout.decode("utf-8", "replace"), r.stderr.decode("utf-8", "replace"), r.stdout + r.stderr


def harmless(text, lines=None):
    """no unsafe character, each line ending in the only line feeds; lines: the expected count"""
    return UNSAFE.search(text) is None and (lines is None or len(text.splitlines()) == lines)


def test_escapes(tmp):
    """Names, file names and keys from inputs are escaped in text output and in messages."""
    with open(BASE) as f:
        base = f.read()
    # a vehicle name with a colour escape, CR/LF, an override and a C1 control (YAML escapes)
    named = os.path.join(tmp, "named.yaml")
    yaml_name = EVIL.encode("unicode_escape").decode("ascii").replace("\\x1b", "\\e").replace("\\x85", "\\N")
    with open(named, "w") as f:
        f.write('name: "%s"\n' % yaml_name + re.sub(r"^name:.*\n", "", base, flags=re.M))
    rc, out, err, raw = run_bytes("check", named)
    first = out.splitlines()[0] if out else ""
    check(rc == 0 and harmless(out) and first.startswith("a\\x1b[31m\\r\\nb\\u202ec\\u2066\\u0085d  ("),
          "check: the vehicle name is printed escaped on its one line (rc %d, %r)" % (rc, first))
    rc, out, err, raw = run_bytes("check", named, "--json")
    check(rc == 0 and b"\x1b" not in raw and b"\r" not in raw, "check --json: the name is a JSON escape (rc %d)" % rc)
    # a file name with the same characters: the message names it escaped, on one line
    evil_file = os.path.join(tmp, "cy" + EVIL + ".csv")
    rc, out, err, raw = run_bytes("cycle", "stats", evil_file)
    check(rc == 2 and harmless(err, 1) and "cy" + EVIL not in err and "cya\\x1b[31m\\r\\nb\\u202e" in err,
          "a missing file with controls in its name: one escaped line (rc %d, %r)" % (rc, err))
    with open(os.path.join(SRC, "data", "cycles", "ece15.csv")) as f, open(evil_file, "w") as g:
        g.write(f.read())
    rc, out, err, raw = run_bytes("cycle", "stats", evil_file)
    check(rc == 0 and harmless(out) and "cya\\x1b[31m" in out, "cycle stats: the file name printed escaped (rc %d)" % rc)
    out_dir = os.path.join(tmp, "out" + EVIL)
    rc, out, err, raw = run_bytes("cycle", "stats", "ece15", "--out", out_dir)
    check(rc == 0 and harmless(out) and "outa\\x1b[31m" in out and os.path.isdir(out_dir),
          "--out DIR with controls: the 'wrote' line escaped, the directory as named (rc %d)" % rc)
    # a key with them (quoted in the message), an unknown option and an unknown command
    keyed = os.path.join(tmp, "keyed.yaml")
    with open(keyed, "w") as f:
        f.write(base + '"ev%s": 1\n' % yaml_name)
    rc, out, err, raw = run_bytes("check", keyed)
    check(rc == 2 and harmless(err, 1) and "eva\\x1b[31m" in err, "an unknown key with controls: one escaped line (%r)" % err)
    for args in (["cycle", "stats", "udds", "--x" + EVIL], ["cy" + EVIL], ["check", BASE, "--set", "ev" + EVIL + "=1"]):
        rc, out, err, raw = run_bytes(*args)
        check(rc == 2 and harmless(err, 1) and "\\x1b[31m" in err, "%r: one escaped line (%r)" % (args[-1][:8], err))
    # a FASTSim database whose names carry them: import --list and the imported file
    db = os.path.join(SRC, "tests", "fuzz", "corpus", "fastsim", "name_controls.csv")
    rc, out, err, raw = run_bytes("import", "fastsim", db, "--list")
    check(rc == 0 and harmless(out) and "\\x1b[31mTOYOTA\\u0085 \\u202eCorolla" in out,
          "import --list: the names escaped (rc %d)" % rc)
    imported = os.path.join(tmp, "imported.yaml")
    rc, out, err, raw = run_bytes("import", "fastsim", db, "--id", "1", "-o", imported)
    check(rc == 0 and harmless(out + err), "import -o: the 'wrote' line escaped (rc %d, %r)" % (rc, out))
    rc, out, err, raw = run_bytes("check", imported)
    check(rc == 0 and harmless(out) and "\\x1b[31mTOYOTA" in out,
          "the imported name reads back as the same characters, printed escaped (rc %d, %r)" % (rc, err))


def main():
    with tempfile.TemporaryDirectory(prefix="ptsim_inputs_") as tmp:
        test_gear_order_warning(tmp)
        good = test_import_rows(tmp)
        test_check_fastsim(tmp, good)
        test_escapes(tmp)
    return TALLY.summary()


if __name__ == "__main__":
    sys.exit(main())
