#!/usr/bin/env python3
"""test_examples.py PTSIM REFDIR [OPTION ...] - every mechanics example against its independent reference.

For each system of reference.py: runs `ptsim mechanics examples/mechanics/STEM.yaml --out DIR`,
reads DIR/mechanics.csv, requires exactly the reference's columns in the reference's order, and
applies the csv-compare tube (tube.py, tolerance 2e-3) against REFDIR/STEM.csv, which the CTest
fixture mechanics.reference writes with reference.py. Prints the worst tube margin of each
example. A missing command, a failed run or a missing file is a failure, never a skip."""
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(SRC, "tests", "cli"))
import clitest  # noqa: E402
import reference  # noqa: E402
import tube  # noqa: E402


def main(argv):
    if len(argv) < 2:
        print("usage: test_examples.py PTSIM REFDIR [PTSIM_OPTION ...]", file=sys.stderr)
        return 2
    ptsim, refdir, extra = argv[0], argv[1], argv[2:]
    env = clitest.test_env(SRC)
    tally = clitest.Tally()
    work = tempfile.mkdtemp(prefix="ptsim_mech_")
    try:
        summary = []
        for cls in reference.SYSTEMS:
            stem = cls.stem
            model = os.path.join(SRC, "examples", "mechanics", stem + ".yaml")
            out = os.path.join(work, stem)
            if not tally.check(os.path.isfile(model), "%s: model file %s missing" % (stem, model)):
                continue
            rc, so, se = clitest.run_ptsim(ptsim, env, "mechanics", model, "--out", out, *extra)
            if not tally.check(rc == 0, "%s: ptsim mechanics exited %d: %s" % (stem, rc, (se or so).strip()[:400])):
                continue
            csv_path = os.path.join(out, "mechanics.csv")
            ref_path = os.path.join(refdir, stem + ".csv")
            if not tally.check(os.path.isfile(csv_path), "%s: no mechanics.csv written" % stem):
                continue
            if not tally.check(os.path.isfile(ref_path), "%s: reference %s missing (fixture mechanics.reference)"
                               % (stem, ref_path)):
                continue
            try:
                test = tube.read_csv(csv_path)
                ref = tube.read_csv(ref_path)
            except ValueError as e:
                tally.check(False, "%s: %s" % (stem, e))
                continue
            tally.check(test.header == ref.header, "%s: columns %s, expected %s" % (stem, test.header, ref.header))
            rep = tube.compare(ref, test)
            name, m, at = rep.worst()
            summary.append("%-18s worst margin %.3g (%s at t = %.6g s), event times %.3g"
                           % (cls.name, m, name, at, rep.event_margin))
            if not tally.check(rep.ok, "%s: outside the tube:\n%s" % (stem, rep.text())):
                continue
        print("worst tube margin per example (fraction of the value half-width used):")
        for line in summary:
            print("  " + line)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return tally.summary()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
