#!/usr/bin/env python3
"""ptsim report in a real browser: headless Chromium (the Debian package `chromium`) opens the page
of a conventional car compared with a power-split hybrid (two cycles) from file://.

Launch 1 (--dump-dom, with the browser's log on stderr): the page's own self-check script (see
src/io/report_html.c) has recorded script errors and console.error calls from the start and, on
load, written into #ptsim-selfcheck the rendered size of every svg element and the text of every
keyed table cell. Checked: no error there and no console message in the browser's log; as many
sized figures as the file has svg elements, each wider and taller than 100 px in a 1200 px
window; every cell the browser shows equals the CLI's JSON (`ptsim check|perf|run --json` run
separately), within half a unit of its last digit. Launch 2 (--screenshot): a PNG of the page's
top saved as report-screenshot.png in the build folder (beside the ptsim binary).

Chromium missing is a failure with a message (scripts/deps.sh test installs it), not a skip.

usage: test_report_browser.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)"""
import html, json, os, re, shutil, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, run_ptsim, test_env  # noqa: E402
import report_page as rp  # noqa: E402

exe = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
env = test_env(src)
t = Tally()

browser = shutil.which("chromium") or ("/usr/bin/chromium" if os.path.exists("/usr/bin/chromium") else None)
if not browser:
    print("FAIL chromium is not installed: the report's browser test needs the Debian package 'chromium' "
          "(scripts/deps.sh test installs it)")
    sys.exit(1)

tmp = tempfile.mkdtemp(prefix="pt_report_browser_")
veh = lambda name: os.path.join(src, "data", "vehicles", name + ".yaml")
vehicles, cycles = [veh("compact_gasoline"), veh("prius_hybrid")], ["udds", "hwfet"]
out = os.path.join(tmp, "page")
rc, so, se = run_ptsim(exe, env, "report", vehicles[0], "--compare", vehicles[1], "--cycles", ",".join(cycles),
                       "--out", out, "--json")
if not t.check(rc == 0, f"report: exit 0 (got {rc}: {se})"):
    sys.exit(t.summary())
page = os.path.join(out, "index.html")
text = open(page, encoding="utf-8").read()
n_svg = len(re.findall(r"<svg\b", text))
url = "file://" + page

# a fresh profile each launch; generous timeouts: the machine may be loaded and chromium slow to start
common = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--hide-scrollbars",
          "--user-data-dir=" + os.path.join(tmp, "profile"), "--window-size=1200,900"]
r = subprocess.run(common + ["--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000", "--dump-dom", url],
                   capture_output=True, text=True, timeout=300)
t.check(r.returncode == 0, f"chromium --dump-dom: exit 0 (got {r.returncode}: {r.stderr[-500:]})")
console = [l for l in r.stderr.splitlines() if ":CONSOLE" in l]
t.check(not console, f"no console message in the browser's log (got {console[:3]})")
m = re.search(r'<pre id="ptsim-selfcheck"[^>]*>(.*?)</pre>', r.stdout, re.S)
if t.check(m is not None and m.group(1).strip(), "the self-check ran on load (its element is filled)"):
    sc = json.loads(html.unescape(m.group(1)))
    t.check(sc["errors"] == [], f"no script error or console.error (got {sc['errors'][:3]})")
    t.check(sc["data"] is True, "the data block parses in the browser")
    figs = sc["figures"]
    # each vehicle: 3 performance figures; per cycle the car has energy, BSFC map and speed, the
    # hybrid also its battery
    t.check(len(figs) == n_svg == 3 + 3 * len(cycles) + 3 + 4 * len(cycles), f"every svg element measured ({len(figs)} of {n_svg})")
    small = [(i, w, h) for i, (w, h) in enumerate(figs) if not (w > 100 and h > 100)]
    t.check(not small, f"every figure rendered with a size (not: {small[:5]})")
    # the numbers shown in the browser are the CLI's
    objs = [rp.cli_objects(lambda e, *a: run_ptsim(exe, e, *a), env, v, cycles, os.path.join(tmp, "cli_out"))
            for v in vehicles]
    cells = sc["cells"]
    scales = {k: s for k, s, _ in rp.page_cells(text)}
    t.check(len(cells) == len(scales) and len(cells) >= 2 * (10 + 8 * len(cycles)),
            f"the browser shows every keyed cell ({len(cells)}, {len(scales)} in the file)")
    for runs in ("runs", "runs_plain"):
        bad = [(k, shown, rp.cli_value(objs, k, runs)) for k, shown in cells
               if not rp.shown_matches(shown, rp.cli_value(objs, k, runs), scales.get(k, 0.0))]
        t.check(not bad, f"cells shown that are not the CLI's number ({runs}): {bad[:5]}")
    t.check(objs[1]["perf"] is not None and "performance not computed" not in r.stdout,
            "the hybrid's performance section has perf's figures")

shot = os.path.join(os.path.dirname(exe), "report-screenshot.png")
if os.path.exists(shot):
    os.unlink(shot)
r = subprocess.run(common + ["--virtual-time-budget=10000", "--screenshot=" + shot, url],
                   capture_output=True, text=True, timeout=300)
ok = os.path.isfile(shot) and os.path.getsize(shot) > 10000
t.check(ok and open(shot, "rb").read(8) == b"\x89PNG\r\n\x1a\n", f"screenshot saved as {shot} (exit {r.returncode})")

shutil.rmtree(tmp, ignore_errors=True)
sys.exit(t.summary())
