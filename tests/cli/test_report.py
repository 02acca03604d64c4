#!/usr/bin/env python3
"""ptsim report: the page of a conventional car (default cycles), a battery-electric car, a
power-split hybrid (perf refuses it: a notice, not a failure) and two vehicles compared. For
each: the embedded data block holds the very objects `ptsim check|perf|run --json` print, every
keyed table cell shows that number (within half a unit of its last digit), the page loads
nothing from elsewhere, and the figures are inline SVG. Bad input: one line, exit 2, no page
(and a page already there is left as it was).

usage: test_report.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)"""
import json, os, re, shutil, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, run_ptsim, test_env  # noqa: E402
import report_page as rp  # noqa: E402

exe = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
env = test_env(src)
t = Tally()
tmp = tempfile.mkdtemp(prefix="pt_report_")
veh = lambda name: os.path.join(src, "data", "vehicles", name + ".yaml")


def run(env_, *args):
    return run_ptsim(exe, env_, *args)


def check_page(label, out, vehicles, cycles, sets=(), expect_perf=None):
    """the page in out: data block = CLI objects, cells = CLI numbers, self-contained"""
    path = os.path.join(out, "index.html")
    if not t.check(os.path.isfile(path), f"{label}: index.html written"):
        return None
    text = open(path, encoding="utf-8").read()
    data = rp.page_data(text)
    if not t.check(data is not None, f"{label}: data block parses"):
        return None
    t.check(data["cycles"] == cycles, f"{label}: cycles {data['cycles']}")
    cli_out = os.path.join(tmp, "cli_out")
    objs = [rp.cli_objects(run, env, v, cycles, cli_out, sets if i == 0 else ()) for i, v in enumerate(vehicles)]
    t.check(len(data["vehicles"]) == len(vehicles), f"{label}: {len(vehicles)} vehicles in the data")
    for i, o in enumerate(objs):
        d = data["vehicles"][i]
        t.check(d["check"] == o["check"], f"{label}: vehicle {i}: the data's check object is ptsim check --json's")
        t.check(d["perf"] == o["perf"], f"{label}: vehicle {i}: the data's perf object is ptsim perf --json's")
        if expect_perf is not None:
            t.check((o["perf"] is not None) == expect_perf[i], f"{label}: vehicle {i}: perf ran: {expect_perf[i]}")
        if o["perf"] is None:
            t.check(d["perf_error"] == o["perf_error"], f"{label}: vehicle {i}: the refusal is perf's message")
            t.check("performance not computed: " + o["perf_error"] in rp.html.unescape(text),
                    f"{label}: vehicle {i}: the performance section says why it is empty")
        for k, c in enumerate(cycles):
            t.check(d["runs"][k] == o["runs"][k], f"{label}: vehicle {i}: the data's {c} object is ptsim run --json's")
    cells = rp.page_cells(text)
    # every vehicle x (check rows, perf rows when it ran, cycle columns) has its cells
    t.check(len(cells) >= len(vehicles) * (10 + 8 * len(cycles)), f"{label}: {len(cells)} keyed cells")
    bad = [(k, s) for k, s, shown in cells if s != rp.expected_scale(k)]
    t.check(not bad, f"{label}: cells with a scale that is not their unit's: {bad[:5]}")
    for runs in ("runs", "runs_plain"):
        bad = [(k, s, shown, rp.cli_value(objs, k, runs)) for k, s, shown in cells
               if not rp.shown_matches(shown, rp.cli_value(objs, k, runs), s)]
        t.check(not bad, f"{label}: cells that do not show the CLI's number ({runs}): {bad[:5]}")
    # the cells also show the data block's numbers (the same objects)
    objs_page = [{"check": d["check"], "perf": d["perf"], "runs": d["runs"]} for d in data["vehicles"]]
    bad = [k for k, s, shown in cells if not rp.shown_matches(shown, rp.cli_value(objs_page, k), s)]
    t.check(not bad, f"{label}: cells that do not show the data block's number: {bad[:5]}")
    # self-contained: nothing fetched from elsewhere
    refs = re.findall(r'\b(?:src|href|xlink:href)\s*=\s*"([^"]*)"', text)
    t.check(all(r.startswith("#") for r in refs), f"{label}: only in-page links (got {[r for r in refs if not r.startswith('#')][:3]})")
    t.check("http://" not in text and "https://" not in text, f"{label}: no http:// or https:// in the page")
    t.check(not re.search(r"url\((?!#)", text) and "@import" not in text, f"{label}: no url() but in-page ones")
    t.check(not re.search(r"<(?:link|img|iframe|object|embed)\b", text), f"{label}: no link, img, iframe, object, embed")
    t.check(not re.search(r"<script\b[^>]*\bsrc", text), f"{label}: no external script")
    t.check('<meta name="viewport"' in text and "@media print" in text, f"{label}: viewport meta and print rules")
    ids = re.findall(r'\bid="([^"]+)"', text)
    t.check(len(ids) == len(set(ids)), f"{label}: ids unique in the page")
    return text


# 1. a conventional car, the default cycles (udds, hwfet, wltc3b), with --json
out = os.path.join(tmp, "conv")
rc, so, se = run(env, "report", veh("compact_gasoline"), "--out", out, "--json")
t.check(rc == 0, f"conventional: exit 0 (got {rc}: {se})")
if rc == 0:
    j = json.loads(so)
    text = check_page("conventional", out, [veh("compact_gasoline")], ["udds", "hwfet", "wltc3b"], expect_perf=[True])
    t.check(j["path"] == os.path.join(out, "index.html") and j["cycles"] == ["udds", "hwfet", "wltc3b"],
            f"--json: path and cycles ({j})")
    if text:
        n_svg = len(re.findall(r"<svg\b", text))
        t.check(j["figures"] == n_svg, f"--json: figures = the page's svg elements ({j['figures']}, {n_svg})")
        # perf: traction diagram, speed, gradeability; each cycle: energy, BSFC map, speed trace
        t.check(n_svg == 3 + 3 * 3, f"conventional: 12 figures (got {n_svg})")
        t.check(text.count(": engine operating points on the BSFC map</figcaption>") == 3, "conventional: a BSFC map per cycle")
        t.check("run_bsfc_map" not in text and "<?xml" not in text and "<!DOCTYPE svg" not in text,
                "conventional: SVG inlined without its prologue")

# 2. a battery-electric car, text output
out = os.path.join(tmp, "bev")
rc, so, se = run(env, "report", veh("bev_compact"), "--out", out, "--cycles", "udds,hwfet")
t.check(rc == 0 and so.startswith("wrote " + os.path.join(out, "index.html")), f"bev: exit 0, 'wrote' line (got {rc}: {so} {se})")
text = check_page("bev", out, [veh("bev_compact")], ["udds", "hwfet"], expect_perf=[True]) if rc == 0 else None
if text:
    t.check(text.count(": motor operating points on the efficiency map</figcaption>") == 2, "bev: a motor map per cycle")
    t.check(len(re.findall(r"<svg\b", text)) == 3 + 3 * 2, "bev: 9 figures")

# 3. a power-split hybrid: perf refuses it, the report does not fail; the SOC trace is there
out = os.path.join(tmp, "prius")
rc, so, se = run(env, "report", veh("prius_hybrid"), "--out", out, "--cycles", "udds", "--json")
t.check(rc == 0, f"hybrid: exit 0 (got {rc}: {se})")
if rc == 0:
    j = json.loads(so)
    # ptsim perf drives hybrids (boost mode by default): the page has their performance, no note
    t.check(len(j["notes"]) == 0, f"hybrid: no note ({j['notes']})")
    text = check_page("hybrid", out, [veh("prius_hybrid")], ["udds"], expect_perf=[True])
    if text:
        t.check("battery state of charge and power" in text, "hybrid: the SOC trace")

# 4. two vehicles: --set changes the first only
out = os.path.join(tmp, "cmp")
sets = ["vehicle.mass_kg=1400"]
rc, so, se = run(env, "report", veh("compact_gasoline"), "--compare", veh("compact_gasoline"), "--set", sets[0],
                 "--cycles", "udds", "--out", out, "--json")
t.check(rc == 0, f"compare: exit 0 (got {rc}: {se})")
if rc == 0:
    text = check_page("compare", out, [veh("compact_gasoline"), veh("compact_gasoline")], ["udds"], sets=sets,
                      expect_perf=[True, True])
    if text:
        data = rp.page_data(text)
        m = [d["check"]["mass_kg"] for d in data["vehicles"]]
        t.check(m == [1400, 1250], f"compare: --set applies to the first vehicle only (masses {m})")
        t.check("(compared)" in text, "compare: the second column of a same-named vehicle is told apart")
        t.check('style="--cols:2"' in text, "compare: figures in two columns")
out = os.path.join(tmp, "cmp2")
rc, so, se = run(env, "report", veh("bev_compact"), "--compare", veh("prius_hybrid"), "--cycles", "hwfet", "--out", out)
t.check(rc == 0, f"compare bev and hybrid: exit 0 (got {rc}: {se})")
if rc == 0:
    check_page("compare bev/hybrid", out, [veh("bev_compact"), veh("prius_hybrid")], ["hwfet"], expect_perf=[True, True])

# 4b. a name with markup in it: shown as text, and the data block still holds it exactly
out = os.path.join(tmp, "markup")
name = 'A </script><img src=x> & "q"'
rc, so, se = run(env, "report", veh("compact_gasoline"), "--cycles", "udds", "--set", "name=" + name, "--out", out)
t.check(rc == 0, f"markup in the name: exit 0 (got {rc}: {se})")
if rc == 0:
    text = check_page("markup", out, [veh("compact_gasoline")], ["udds"], sets=["name=" + name])
    if text:
        t.check(rp.page_data(text)["vehicles"][0]["check"]["name"] == name, "markup: the data block holds the name")
        t.check("<img" not in text and "A &lt;/script&gt;&lt;img src=x&gt; &amp; &quot;q&quot;" in text,
                "markup: the name is escaped where it is shown")

# 5. bad input: one line on stderr, exit 2, no page; a page already there stays as it was
bad_yaml = os.path.join(tmp, "bad.yaml")
with open(bad_yaml, "w") as f:
    f.write("name: broken\nvehicle: {mass_kg: -5}\n")
cases = [
    ("missing vehicle file", [os.path.join(tmp, "nope.yaml")]),
    ("bad vehicle file", [bad_yaml]),
    ("unknown cycle", [veh("compact_gasoline"), "--cycles", "udds,nosuchcycle"]),
    ("empty cycle name", [veh("compact_gasoline"), "--cycles", "udds,,hwfet"]),
    ("unknown --set key", [veh("compact_gasoline"), "--set", "vehicle.no_such_key=1"]),
    ("bad --compare file", [veh("compact_gasoline"), "--compare", bad_yaml]),
    ("unknown option", [veh("compact_gasoline"), "--cycle", "udds"]),
]
for label, args in cases:
    out = os.path.join(tmp, "bad_" + re.sub(r"\W", "_", label))
    rc, so, se = run(env, "report", *args, "--out", out)
    lines = se.strip().splitlines()
    t.check(rc == 2, f"{label}: exit 2 (got {rc})")
    t.check(len(lines) == 1, f"{label}: one line on stderr (got {lines})")
    t.check(not os.path.exists(os.path.join(out, "index.html")), f"{label}: no index.html")
    t.check(so == "", f"{label}: nothing on stdout")
rc, so, se = run(env, "report", veh("compact_gasoline"))
t.check(rc == 2 and "--out" in se and len(se.strip().splitlines()) == 1, f"no --out: exit 2, one line ({rc}: {se})")
out = os.path.join(tmp, "keep")
os.makedirs(out)
with open(os.path.join(out, "index.html"), "w") as f:
    f.write("old page\n")
rc, so, se = run(env, "report", veh("compact_gasoline"), "--cycles", "nosuchcycle", "--out", out)
t.check(rc == 2 and open(os.path.join(out, "index.html")).read() == "old page\n", "a failed report leaves the old page")
t.check(sorted(os.listdir(out)) == ["index.html"], f"a failed report leaves no temporary ({os.listdir(out)})")

# 6. allocation failures (the PTSIM_FAIL_ALLOC hook, docs/testing.md): the k-th allocation refused,
# for k growing by about a third each time until the report no longer reaches it. Every failing
# run exits 1 with one line and writes no page. (tests/cli/test_alloc_fail.py sweeps every k of
# the commands the report runs; the report's own allocations are few, so a sample suffices.)
short = os.path.join(tmp, "short.csv")
with open(short, "w") as f:
    f.write("time_s,speed_kmh\n" + "".join(f"{i},{v}\n" for i, v in enumerate([0, 8, 20, 30, 35, 30, 18, 6, 0])))
k, reached, failed_runs = 1, True, []
while k < 200000:
    out = os.path.join(tmp, f"alloc_{k}")
    env_k = dict(env, PTSIM_FAIL_ALLOC=str(k))
    rc, so, se = run(env_k, "report", veh("compact_gasoline"), "--cycles", short, "--out", out)
    if rc == 0:
        break
    lines = [l for l in se.splitlines() if "warning:" not in l]
    if not (rc == 1 and len(lines) == 1 and "test hook" not in se and not os.path.exists(os.path.join(out, "index.html"))):
        failed_runs.append((k, rc, se.strip()[:300]))
    k = max(k + 1, int(k * 1.35))
t.check(rc == 0 and k > 100, f"allocation failures: the sweep ends in a report that succeeds (k = {k}, exit {rc})")
t.check(not failed_runs, f"allocation failures: exit 1, one line, no page (not: {failed_runs[:3]})")

shutil.rmtree(tmp)
sys.exit(t.summary())
