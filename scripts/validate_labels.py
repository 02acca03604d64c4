#!/usr/bin/env python3
"""Validation against published figures: every conventional and battery-electric row of FASTSim's
vehicle database (data/vehicles/fastsim/FASTSim_py_veh_db.csv) among the 2016 US vehicles (rows 1
to 22), whose val* columns hold EPA window-sticker values (valUddsMpgge, valHwyMpgge,
valCombMpgge; valUddsKwhPerMile, valHwyKwhPerMile, valCombKwhPerMile) and a published 0-60 mph
time (val0To60Mph), is imported with `ptsim import fastsim`, then
  - run with FASTSim's 1-s model (`ptsim run --model fastsim --label`),
  - run with the native model on the imported file (`ptsim run --label`; the Willans line for
    conventional cars, whose imported files have no fuel map),
  - accelerated with `ptsim perf` (t_0_60_mph_s),
and each result is set against the published value (adjusted label figures: city = UDDS,
highway = HWFET, combined 55/45; BEV energy at the wall in kWh/mi). Rows 27 to 68 are left out:
for the non-US rows the val* figures are not EPA data, and rows 27 to 30 repeat other rows'
numbers (data/vehicles/fastsim/README.md, "Cautions about the val* columns").

usage: scripts/validate_labels.py PTSIM            rewrite the tables of docs/validation.md
       scripts/validate_labels.py PTSIM --check    compare with the bounds below, exit 1 if worse
"""
import csv, json, os, statistics, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DB = os.path.join(ROOT, "data", "vehicles", "fastsim", "FASTSim_py_veh_db.csv")
DOC = os.path.join(ROOT, "docs", "validation.md")
BEGIN, END = "<!-- BEGIN VALIDATION -->", "<!-- END VALIDATION -->"
LAST_ROW = 22  # the 2016 US vehicles with EPA label values

# --check: the median and the largest absolute relative error (percent) allowed per model and
# quantity: the figures measured on 2026-12-17 (docs/validation.md: medians 5.8, 7.7, 4.9, 7.4 and
# 5.6 %, largest 19.9, 20.8, 13.4, 13.0 and 41.0 %) with about a quarter added, so that a change
# that makes the agreement worse fails while rounding and refactoring do not.
BOUNDS = {
    ("fastsim", "conv"): (7.5, 25.0),
    ("native", "conv"): (10.0, 26.0),
    ("fastsim", "bev"): (6.5, 17.0),
    ("native", "bev"): (9.5, 16.5),
    ("perf", "0-60"): (7.5, 50.0),
}


def num(row, key):
    try:
        v = float(row.get(key, "") or "nan")
    except ValueError:
        return None
    return v if v == v and v > 0 else None


def run_json(args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        return None, (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
    return json.loads(r.stdout), None


def label(ptsim, yaml_path, extra):
    d, err = run_json([ptsim, "run", yaml_path, "--cycle", "udds", "--label", "--json"] + extra)
    if d is None:
        return None, err
    out = {}
    for key, name in (("city", "label_city"), ("hwy", "label_highway"), ("comb", "label_combined")):
        lab = d[name]
        v = lab["adjusted"]
        if lab["unit"] == "mpgge" and d.get("mpg_us") is None:
            v = 33.7 / v  # a BEV's mpgge at the wall -> kWh/mi at the wall
        out[key] = v
    return out, None


def pct(model, ref):
    return 100.0 * (model - ref) / ref


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    ptsim = os.path.abspath(sys.argv[1])
    check = "--check" in sys.argv[2:]
    rows = list(csv.DictReader(open(DB, encoding="utf-8-sig")))
    results = []  # (id, name, kind, quantity, published, fastsim, native)
    accel = []  # (id, name, published, perf)
    notes = []
    with tempfile.TemporaryDirectory() as tmp:
        for row in rows:
            kind = row["vehPtType"]
            if kind not in ("Conv", "BEV"):
                continue
            vid, name = row["Selection"], row["Scenario name"]
            if int(vid) > LAST_ROW:
                continue
            if kind == "Conv":
                pub = {k: num(row, c) for k, c in (("city", "valUddsMpgge"), ("hwy", "valHwyMpgge"), ("comb", "valCombMpgge"))}
            else:
                pub = {k: num(row, c) for k, c in (("city", "valUddsKwhPerMile"), ("hwy", "valHwyKwhPerMile"), ("comb", "valCombKwhPerMile"))}
            t60 = num(row, "val0To60Mph")
            if not any(pub.values()) and t60 is None:
                continue
            path = os.path.join(tmp, f"v{vid}.yaml")
            r = subprocess.run([ptsim, "import", "fastsim", DB, "--id", vid, "-o", path], capture_output=True, text=True)
            if r.returncode != 0:
                notes.append(f"{vid} {name}: import failed: {r.stderr.strip()}")
                continue
            if any(pub.values()):
                fs, err_f = label(ptsim, path, ["--model", "fastsim"])
                nat, err_n = label(ptsim, path, ["--fuel-model", "willans"] if kind == "Conv" else [])
                if err_f:
                    notes.append(f"{vid} {name}: fastsim model: {err_f}")
                if err_n:
                    notes.append(f"{vid} {name}: native model: {err_n}")
                for q in ("city", "hwy", "comb"):
                    if pub[q] is not None:
                        results.append((vid, name, kind.lower(), q, pub[q], fs and fs[q], nat and nat[q]))
            if t60 is not None:
                d, err = run_json([ptsim, "perf", path, "--json"])
                if d is None or d.get("t_0_60_mph_s") is None:
                    notes.append(f"{vid} {name}: perf: {err or 'no 0-60 mph time'}")
                else:
                    accel.append((vid, name, t60, d["t_0_60_mph_s"]))

    # summary statistics of the absolute relative errors
    def stats(errs):
        a = [abs(e) for e in errs]
        return (statistics.median(a), max(a), statistics.mean(errs), len(a)) if a else None

    summary = {}
    for kind in ("conv", "bev"):
        for model, col in (("fastsim", 5), ("native", 6)):
            errs = [pct(r[col], r[4]) for r in results if r[2] == kind and r[col] is not None]
            summary[(model, kind)] = stats(errs)
    summary[("perf", "0-60")] = stats([pct(a[3], a[2]) for a in accel])

    if check:
        bad = 0
        for key, (med_max, max_max) in BOUNDS.items():
            s = summary.get(key)
            if s is None:
                print(f"FAIL {key}: no results")
                bad += 1
                continue
            ok = s[0] <= med_max and s[1] <= max_max
            print(f"{'ok  ' if ok else 'FAIL'} {key[0]} {key[1]}: median |error| {s[0]:.1f} % (bound {med_max}), "
                  f"largest {s[1]:.1f} % (bound {max_max}), {s[3]} figures")
            bad += not ok
        for n in notes:
            print("note:", n)
        return 1 if bad else 0

    unit = {"conv": "mpgge", "bev": "kWh/mi"}
    lines = ["| model | vehicles | figures | median abs. error | largest abs. error | mean error (bias) |",
             "|---|---|---|---|---|---|"]
    names = {"fastsim": "FASTSim 1-s model (`--model fastsim`)", "native": "native model on the imported file",
             "perf": "`ptsim perf` 0-60 mph"}
    for key in (("fastsim", "conv"), ("native", "conv"), ("fastsim", "bev"), ("native", "bev"), ("perf", "0-60")):
        s = summary.get(key)
        if s is None:
            continue
        what = {"conv": "conventional, label fuel economy", "bev": "battery-electric, label energy",
                "0-60": "conventional and battery-electric"}[key[1]]
        lines.append(f"| {names[key[0]]} | {what} | {s[3]} | {s[0]:.1f} % | {s[1]:.1f} % | {s[2]:+.1f} % |")
    lines += ["", "| id | vehicle | figure | published | FASTSim model | error | native | error |",
              "|---|---|---|---|---|---|---|---|"]
    qn = {"city": "city", "hwy": "highway", "comb": "combined"}
    for vid, name, kind, q, pub, fs, nat in results:
        u = unit[kind]
        f = lambda v: "-" if v is None else (f"{v:.3f}" if kind == "bev" else f"{v:.1f}")
        e = lambda v: "-" if v is None else f"{pct(v, pub):+.1f} %"
        lines.append(f"| {vid} | {name} | {qn[q]} ({u}) | {f(pub)} | {f(fs)} | {e(fs)} | {f(nat)} | {e(nat)} |")
    lines += ["", "| id | vehicle | published 0-60 mph | `ptsim perf` | error |", "|---|---|---|---|---|"]
    for vid, name, pub, t in accel:
        lines.append(f"| {vid} | {name} | {pub:.1f} s | {t:.1f} s | {pct(t, pub):+.1f} % |")
    if notes:
        lines += [""] + ["- " + n for n in notes]
    text = open(DOC).read()
    head, rest = text.split(BEGIN)
    _, tail = rest.split(END)
    open(DOC, "w").write(head + BEGIN + "\n" + "\n".join(lines) + "\n" + END + tail)
    print(f"{len(results)} label figures and {len(accel)} 0-60 times written to {DOC}")
    for key, s in summary.items():
        if s:
            print(f"  {key[0]} {key[1]}: median |error| {s[0]:.1f} %, largest {s[1]:.1f} %, mean {s[2]:+.1f} %, {s[3]} figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
