#!/usr/bin/env python3
"""The JSON a command gives.
- Numbers are the shortest text that reads back to the same double: for every number of a few
  commands' --json output, the token read as a double gives the same value, and its significant
  digits are those of Python's repr of that double (the shortest round-trip form); whole numbers
  print as integers ("1370", not "1.37e+03" or "1370.0").
- --out writes summary.json beside the CSV and plots: the same object as --json prints, with
  --json and without it (then the text still goes to stdout).

usage: test_json_numbers.py PTSIM   (PTSIM_SOURCE_DIR in the environment names the source tree)
Prints "N passed, N failed".
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clitest  # noqa: E402

PTSIM = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "ptsim"
SRC = os.environ.get("PTSIM_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
ENV = clitest.test_env(SRC)
TALLY = clitest.Tally()
COMPACT = os.path.join(SRC, "data", "vehicles", "compact_gasoline.yaml")


def significant(text):
    """the significant digits of a number's text: no sign, point, exponent, leading or trailing zeros"""
    mant = text.lower().lstrip("-").split("e")[0].replace(".", "")
    return mant.strip("0") or "0"


def tokens_of(out):
    found = []

    def keep(s):
        found.append(s)
        return float(s)

    json.loads(out, parse_float=keep, parse_int=keep)
    return found


CASES = [
    ("cycle stats", ["cycle", "stats", "udds", "--json"]),
    ("run", ["run", COMPACT, "--cycle", "udds", "--json"]),
    ("perf", ["perf", COMPACT, "--json"]),
    ("engine map", ["engine", "map", COMPACT, "--json"]),
    ("roadload", ["roadload", COMPACT, "--json"]),
]

for name, args in CASES:
    rc, out, err = clitest.run_ptsim(PTSIM, ENV, *args)
    if not TALLY.check(rc == 0, f"{name}: exit 0 ({err.strip()[:200]})"):
        continue
    toks = tokens_of(out)
    TALLY.check(len(toks) > 5, f"{name}: has numbers ({len(toks)})")
    longer = [t for t in toks if significant(t) != significant(repr(float(t)))]
    TALLY.check(not longer, f"{name}: every number is its shortest round-trip text (first offenders: {longer[:5]})")
    floats_as_ints = [t for t in toks if float(t) == int(float(t)) and abs(float(t)) < 1e15 and not t.lstrip("-").isdigit()]
    TALLY.check(not floats_as_ints, f"{name}: whole numbers print as integers (offenders: {floats_as_ints[:5]})")

MECH = os.path.join(SRC, "examples", "mechanics", "first.yaml")
OUT_CASES = [
    ("cycle stats", ["cycle", "stats", "udds"]),
    ("roadload", ["roadload", COMPACT]),
    ("engine map", ["engine", "map", COMPACT]),
    ("engine kinematics", ["engine", "kinematics", COMPACT, "--speed-rpm", "3000"]),
    ("coastdown", ["coastdown", COMPACT]),
    ("mechanics", ["mechanics", MECH]),
    ("run", ["run", COMPACT, "--cycle", "udds"]),
    ("perf", ["perf", COMPACT]),
    ("gears design", ["gears", "design", COMPACT, "--gears", "6"]),
    ("clutch spring", ["clutch", "spring", "--e-pa", "206e9", "--poisson", "0.3", "--outer-diameter-mm", "220",
                       "--inner-diameter-mm", "160", "--thickness-mm", "2.2", "--cone-height-mm", "3.5",
                       "--deflection-mm", "2"]),
    ("clutch engage", ["clutch", "engage", COMPACT, "--gear", "1"]),
    ("shift", ["shift", COMPACT, "--type", "dct", "--from", "1", "--to", "2"]),
    ("bondgraph", ["bondgraph", os.path.join(SRC, "examples", "bondgraph", "two_inertia_shaft.yaml"), "--linear"]),
    ("driveline", ["driveline", COMPACT, "--model", "full", "--t-end-s", "0.5"]),
]
with tempfile.TemporaryDirectory(prefix="ptsim_summary_") as tmp:
    for i, (name, args) in enumerate(OUT_CASES):
        d1, d2 = os.path.join(tmp, f"{i}j"), os.path.join(tmp, f"{i}t")
        rc, out, err = clitest.run_ptsim(PTSIM, ENV, *args, "--json", "--out", d1)
        if not TALLY.check(rc == 0, f"{name} --json --out: exit 0 ({err.strip()[:200]})"):
            continue
        path = os.path.join(d1, "summary.json")
        if TALLY.check(os.path.isfile(path), f"{name} --json --out: summary.json written"):
            with open(path) as f:
                TALLY.check(json.load(f) == json.loads(out), f"{name}: summary.json is the --json object")
        rc, out2, err = clitest.run_ptsim(PTSIM, ENV, *args, "--out", d2)
        if not TALLY.check(rc == 0, f"{name} --out: exit 0 ({err.strip()[:200]})"):
            continue
        TALLY.check(out2.strip() and not out2.lstrip().startswith("{"), f"{name} --out: text on stdout")
        path2 = os.path.join(d2, "summary.json")
        if TALLY.check(os.path.isfile(path2), f"{name} --out without --json: summary.json written"):
            with open(path2) as f:
                TALLY.check(json.load(f) == json.loads(out), f"{name}: the same object without --json")

sys.exit(TALLY.summary())
