"""report_page.py - what the report tests share: reading the page of `ptsim report` (its data
block and its keyed table cells) and comparing the numbers shown with the CLI's own JSON.

A keyed cell carries data-key="V/WHAT/..." (V the vehicle's index; WHAT check, perf, or runs/K
for the K-th cycle; then the JSON key) and, when the number shown is scaled, data-scale (the
factor from the JSON number to the one shown). The CLI's JSON comes from separate runs of
`ptsim check|perf|run --json` on the same vehicle, so an equality here says the page shows what
the commands print."""
import html
import json
import re

NONE = "\u2014"  # what a cell shows for null or a missing key

DATA_RE = re.compile(r'<script type="application/json" id="ptsim-data">(.*?)</script>', re.S)
CELL_RE = re.compile(r'<t[hd][^>]*?data-key="([^"]+)"(?: data-scale="([^"]+)")?>([^<]*)</t[hd]>')


def page_data(text):
    """the page's embedded data block, parsed; None when there is none or it does not parse"""
    m = DATA_RE.search(text)
    try:
        return json.loads(m.group(1)) if m else None
    except ValueError:
        return None


# the factor from a JSON number to the number shown (W shown as kW, kWh/km as kWh/100 km); 1 else
SCALES = {"engine_peak_power_w": 1e-3, "motor_max_power_w": 1e-3, "battery_kwh_per_km": 100.0}


def expected_scale(key):
    """the data-scale a cell of key must carry (0: none)"""
    return SCALES.get(key.split("/")[-1], 0.0)


def page_cells(text):
    """[(key, scale, shown text)] of the page's keyed table cells, as written in the file"""
    return [(k, float(s) if s else 0.0, html.unescape(t)) for k, s, t in CELL_RE.findall(text)]


def split_key(key):
    """'0/runs/2/fuel_l_per_100km' -> (0, ('runs', 2), 'fuel_l_per_100km'); ('check',) or ('perf',)"""
    parts = key.split("/")
    v = int(parts[0])
    if parts[1] == "runs":
        return v, ("runs", int(parts[2])), "/".join(parts[3:])
    return v, (parts[1],), "/".join(parts[2:])


def tolerance(text):
    """Half a unit of the last digit shown: the cells print with a fixed number of decimals
    (%.Nf), so a correct cell is within that of the exact number; 1e-12 relative on top for the
    binary-to-decimal step."""
    d = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-d)


def shown_matches(text, value, scale):
    """1 when a cell's text shows value (a JSON number, string, list or None) at scale"""
    if value is None or value == []:
        return text == NONE
    if isinstance(value, str):
        return text == value
    if isinstance(value, list):
        parts = text.split(", ") if text else []
        return len(parts) == len(value) and all(shown_matches(p, x, scale) for p, x in zip(parts, value))
    if isinstance(value, bool):
        return False
    try:
        x = float(text)
    except ValueError:
        return False
    want = value * scale if scale else value
    return abs(x - want) <= tolerance(text) * (1 + 1e-12) + 1e-12 * abs(want)


def cli_objects(run, env, vehicle, cycles, out_dir, sets=()):
    """the CLI's --json objects of one vehicle: {'check': ..., 'perf': ... or None, 'runs': [...]
    (run --json --out out_dir), 'runs_plain': [...] (run --json)}"""
    extra = [a for s in sets for a in ("--set", s)]
    out = {}
    rc, so, se = run(env, "check", vehicle, "--json", *extra)
    out["check"] = json.loads(so) if rc == 0 else None
    rc, so, se = run(env, "perf", vehicle, "--json", *extra)
    out["perf"] = json.loads(so) if rc == 0 else None
    out["perf_error"] = None if rc == 0 else se.strip()
    out["runs"], out["runs_plain"] = [], []
    for c in cycles:
        # with --out, as the report runs it: a run that records takes the general step, one that
        # does not may take a lean loop that agrees to rounding (src/core/consumption/drive.c)
        rc, so, se = run(env, "run", vehicle, "--cycle", c, "--json", "--out", out_dir, *extra)
        out["runs"].append(json.loads(so) if rc == 0 else None)
        rc, so, se = run(env, "run", vehicle, "--cycle", c, "--json", *extra)
        out["runs_plain"].append(json.loads(so) if rc == 0 else None)
    return out


def cli_value(objs, key, runs="runs"):
    """the CLI's JSON value behind a cell key (objs: one cli_objects per vehicle; runs: which
    run objects, 'runs' or 'runs_plain'); a key the object lacks gives None (the cell shows the
    dash then)"""
    v, where, name = split_key(key)
    o = objs[v][where[0]] if where[0] != "runs" else objs[v][runs][where[1]]
    return None if o is None else o.get(name)
