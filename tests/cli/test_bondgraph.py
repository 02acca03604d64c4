#!/usr/bin/env python3
"""CLI tests of `ptsim bondgraph`: the --json keys (states, causality, derivative_causality,
algebraic_loops, a, b, c, d, eigenvalues, natural_frequencies_hz, damping_ratios, frf), the
mass-spring-damper's numbers against its closed form (w_n = sqrt(k/m), zeta = b / (2 sqrt(k m)),
A = [[-b/m, -k], [1/m, 0]]), the --out files (graph.dot, frf.csv, simulation.csv, plots,
summary.json), --equations text and latex, and the bad-input classes: a bond with an unknown
end, a junction with one bond, --frf on a graph with no source, a causality conflict; each gives
one line FILE:LINE:COL: field: reason (or "ptsim: ..." for an option) naming the bond or element,
nothing on stdout, and exit 2.

usage: test_bondgraph.py PATH/TO/ptsim   (PTSIM_SOURCE_DIR in the environment)
"""
import json, math, os, re, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from clitest import Tally, run_ptsim, test_env

exe = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
env = test_env(src)
t = Tally()
tmp = tempfile.mkdtemp(prefix="pt_bg_")
ex = os.path.join(src, "examples", "bondgraph")


def write(name, text):
    path = os.path.join(tmp, name)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def run(*args):
    return run_ptsim(exe, env, "bondgraph", *args, cwd=tmp)


def run_json(*args):
    rc, out, err = run(*args, "--json")
    try:
        return rc, json.loads(out), err
    except ValueError:
        return rc, None, err


MSD = """\
name: msd
elements:
  F:  {type: Se, input: force, value: 10}
  m:  {type: I, inertia: 2.0}
  k:  {type: C, compliance: 1e-3}
  b:  {type: R, resistance: 5.0}
  j1: {type: "1"}
bonds:
  - [F, j1]
  - [j1, m]
  - [j1, k]
  - [j1, b]
outputs: [m.f, k.e]
simulation: {t_end_s: 4.0, dt_out_s: 0.01}
"""
write("msd.yaml", MSD)

# ---- JSON keys and the closed form -------------------------------------------------------
rc, j, err = run_json("msd.yaml", "--frf", "force:m.f", "--points", "50", "--equations", "text")
t.check(rc == 0 and j is not None, "--json exits 0 with one object (rc %d, %r)" % (rc, err))
j = j or {}
for key in ("states", "causality", "derivative_causality", "algebraic_loops", "a", "b", "c", "d", "eigenvalues",
            "natural_frequencies_hz", "damping_ratios", "frf", "equations"):
    t.check(key in j, "--json has key " + key)
t.check(j.get("states") == ["p_m", "q_k"], "states p_m, q_k (got %r)" % j.get("states"))
caus = j.get("causality") or []
t.check(len(caus) == 4 and all(set(c) >= {"bond", "effort_from", "stroke"} for c in caus),
        "causality: one entry per bond with bond, effort_from, stroke")
t.check([c.get("effort_from") for c in caus] == ["F", "j1", "k", "b"], "SCAP: F, j1, k, b set the efforts (got %r)"
        % [c.get("effort_from") for c in caus])
t.check(j.get("derivative_causality") == [] and j.get("algebraic_loops") == [], "no derivative causality, no loop")
m, k, b = 2.0, 1000.0, 5.0
a_ref = [-b / m, -k, 1 / m, 0.0]
t.check(all(abs(x - y) <= 1e-12 * (1 + abs(y)) for x, y in zip(j.get("a", []), a_ref)) and len(j.get("a", [])) == 4,
        "A = [[-b/m, -k], [1/m, 0]] (got %r)" % j.get("a"))
t.check(j.get("b") == [1, 0], "B = [1, 0] (got %r)" % j.get("b"))
fn = j.get("natural_frequencies_hz") or [0]
zr = j.get("damping_ratios") or [0]
t.check(len(fn) == 1 and abs(fn[0] * 2 * math.pi - math.sqrt(k / m)) <= 1e-9 * math.sqrt(k / m),
        "natural frequency sqrt(k/m) / 2 pi (got %r)" % fn)
t.check(len(zr) == 1 and abs(zr[0] - b / (2 * math.sqrt(k * m))) <= 1e-9, "damping ratio b / (2 sqrt(k m)) (got %r)" % zr)
t.check(len(j.get("eigenvalues", [])) == 2 and all(set(e) == {"re", "im"} for e in j["eigenvalues"]),
        "eigenvalues: two {re, im}")
frf = j.get("frf") or {}
t.check(all(len(frf.get(key, [])) == 50 for key in ("f_hz", "magnitude", "phase_deg")), "frf: 50 points of each list")
# velocity per force: |H| = w / sqrt((k - m w^2)^2 + (b w)^2)
if frf.get("f_hz"):
    w = 2 * math.pi * frf["f_hz"][10]
    h = w / math.hypot(k - m * w * w, b * w)
    t.check(abs(frf["magnitude"][10] - h) <= 1e-9 * h, "frf magnitude at one point matches the closed form")
t.check("dp_m/dt = -2.5 p_m - 1000 q_k + force" in j.get("equations", ""), "equations text (got %r)" % j.get("equations"))

rc, out, err = run("msd.yaml", "--equations", "latex")
t.check(rc == 0 and "\\frac{dp_{m}}{dt} &= -2.5\\,p_{m} - 1000\\,q_{k} + \\mathrm{force}" in out,
        "equations latex (got %r)" % out[:400])
rc, out, err = run("msd.yaml", "--linear", "--causality")
t.check(rc == 0 and "A =" in out and "bond 0 [F, j1]: effort from F, stroke at j1" in out, "--linear and --causality text")

# ---- the examples -----------------------------------------------------------------------
rc, j, err = run_json(os.path.join(ex, "rigid_gear_derivative.yaml"))
t.check(rc == 0 and j and j.get("derivative_causality") == ["J2"], "derivative causality names J2 (%r)" % (j or {}).get(
    "derivative_causality"))
t.check(j is not None and j.get("simplified") is True and len(j.get("a", [])) == 1
        and abs(j["a"][0] + 0.2 * 9.0 / (0.1 + 9.0 * 0.9)) < 1e-12,
        "rigid gear: derivative causality folded in, A = -b n^2 / (J1 + n^2 J2) (%r)" % (j or {}).get("a"))
rc, j, err = run_json(os.path.join(ex, "flow_driven_inertia.yaml"))
t.check(rc == 0 and j and j.get("derivative_causality") == ["J"] and j.get("simplified") is False and "a" not in j
        and "depends on V" in j.get("derivative_note", ""), "flow-driven inertia: reported, not simplified (%r)" % j)
rc, j, err = run_json(os.path.join(ex, "resistor_loop.yaml"))
t.check(rc == 0 and j and j.get("algebraic_loops") == [["R1", "R2"]], "algebraic loop names R1, R2 (%r)" % (j or {}).get(
    "algebraic_loops"))
rc, j, err = run_json(os.path.join(ex, "dc_motor.yaml"), "--simulate")
w_ref = 0.05 * 12 / (1.0 * 1e-5 + 0.05 ** 2)
final = (j or {}).get("final", {})
t.check(rc == 0 and abs(final.get("J.f", 0) - w_ref) <= 1e-6 * w_ref, "DC motor steady speed K V / (R b + K^2) (got %r)"
        % final.get("J.f"))

# ---- --out ------------------------------------------------------------------------------
out_dir = os.path.join(tmp, "out")
rc, out, err = run("msd.yaml", "--frf", "force:k.e", "--simulate", "--out", out_dir)
t.check(rc == 0, "--out exits 0 (%r)" % err)
for name in ("graph.dot", "frf.csv", "frf.svg", "frf.png", "simulation.csv", "simulation.svg", "simulation.png",
             "summary.json"):
    t.check(os.path.isfile(os.path.join(out_dir, name)), "--out writes " + name)
if os.path.isfile(os.path.join(out_dir, "graph.dot")):
    dot = open(os.path.join(out_dir, "graph.dot"), encoding="utf-8").read()
    t.check(dot.startswith("digraph") and dot.count("->") == 4, "graph.dot: a digraph with the four bonds")
    # the causal strokes: one edge per bond, the stroke marker at the end the JSON causality names
    rc2, jc, _ = run_json("msd.yaml")
    for c in (jc or {}).get("causality", []):
        edge = re.search(r"^  %s -> %s \[dir=both, arrowhead=(\w+), arrowtail=(\w+)" % (c["from"], c["to"]), dot, re.M)
        head_stroke = c["stroke"] == c["to"]
        t.check(edge is not None and (edge.group(1) == "teelhalfopen") == head_stroke
                and (edge.group(2) == "tee") == (not head_stroke),
                "graph.dot: bond %d has its stroke at %s" % (c["bond"], c["stroke"]))
t.check(os.path.isfile(os.path.join(out_dir, "graph.svg")) and
        open(os.path.join(out_dir, "graph.svg"), encoding="utf-8").read().lstrip().startswith("<?xml"),
        "--out writes graph.svg (Graphviz dot)")
# without the dot program: graph.dot, one warning line, exit 0
no_dot_env = dict(env)
no_dot_env["PATH"] = os.path.join(tmp, "empty_path")
os.makedirs(no_dot_env["PATH"], exist_ok=True)
nd_dir = os.path.join(tmp, "out_nodot")
rc, out, err = run_ptsim(exe, no_dot_env, "bondgraph", "msd.yaml", "--out", nd_dir, cwd=tmp)
t.check(rc == 0 and os.path.isfile(os.path.join(nd_dir, "graph.dot")) and not os.path.exists(os.path.join(nd_dir, "graph.svg"))
        and err.count("\n") == 1 and "warning" in err and "dot" in err, "no dot program: graph.dot and a warning (%r)" % err)
# a nonlinear graph: linearised at the initial states, and at --at
rc, j, err = run_json(os.path.join(ex, "friction_oscillator.yaml"))
la = (j or {}).get("linearised_at", {})
t.check(rc == 0 and j.get("linear_graph") is False and la.get("states") == {"p_m": 0.4, "q_k": 0.02}
        and abs(j["a"][1] + (400 + 3 * 2e5 * 0.02 ** 2)) < 1e-9, "friction oscillator: linearised_at the initial states (%r)" % la)
rc, j, err = run_json(os.path.join(ex, "friction_oscillator.yaml"), "--at", "q_k=0,p_m=0")
t.check(rc == 0 and abs(j["a"][1] + 400) < 1e-12 and j["linearised_at"]["states"]["q_k"] == 0,
        "--at q_k=0: the spring's slope at zero (%r)" % (j or {}).get("a"))
rc, out, err = run(os.path.join(ex, "friction_oscillator.yaml"), "--at", "q_x=1")
t.check(rc == 2 and "q_x" in err, "--at an unknown name: exit 2 (%r)" % err)
rc, out, err = run(os.path.join(ex, "friction_oscillator.yaml"), "--equations", "text")
t.check(rc == 0 and "e_fr = 3 tanh(f_fr / 0.05) + 0.5 f_fr" in out and "e_k = 400 q_k + 200000 q_k^3" in out
        and "e_dr = 4 f_dr |f_dr|" in out, "--equations prints the nonlinear laws (%r)" % out[:600])
rc, out, err = run(os.path.join(ex, "friction_oscillator.yaml"), "--equations", "latex")
t.check(rc == 0 and "e_{fr} &= 3\\tanh(f_{fr} / 0.05)" in out and "\\lvert f_{dr} \\rvert" in out,
        "--equations latex prints the laws (%r)" % out[:600])
# a table law from a CSV beside the file: a straight line is the linear law (same final speed)
write("line.csv", "flow,effort\n-10,-50\n10,50\n")
write("bad_rows.csv", "flow,effort\n-1,-5\n1,5\n0.5,6\n")
write("csv_law.yaml", MSD.replace("{type: R, resistance: 5.0}", "{type: R, law: table, file: line.csv}"))
write("csv_bad.yaml", MSD.replace("{type: R, resistance: 5.0}", "{type: R, law: table, file: bad_rows.csv}"))
rc1, j1, _ = run_json("csv_law.yaml", "--simulate")
rc2, j2, _ = run_json("msd.yaml", "--simulate")
t.check(rc1 == 0 and rc2 == 0 and abs(j1["final"]["m.f"] - j2["final"]["m.f"]) <= 1e-9 * abs(j2["final"]["m.f"]),
        "a CSV table law on a line equals the linear R")
rc, out, err = run("csv_bad.yaml")
t.check(rc == 2 and err.startswith("bad_rows.csv:4:1: elements.b.file: flows must increase") and err.count("\n") == 1,
        "a CSV table not increasing: one line at the CSV row (%r)" % err)
rc, j, err = run_json(os.path.join(ex, "variable_gear.yaml"), "--simulate")
t.check(rc == 0 and j.get("linear_graph") is False and "linearised_at" in j, "variable gear (MTF): runs (%r)" % err)
if os.path.isfile(os.path.join(out_dir, "simulation.csv")):
    lines = open(os.path.join(out_dir, "simulation.csv"), encoding="utf-8").read().splitlines()
    t.check(lines[0] == "time_s,m.f,k.e" and len(lines) == 402, "simulation.csv header and 401 rows (%r, %d)"
            % (lines[0], len(lines)))
    # the step response of the spring force: F (1 - e^(-s t) (cos(wd t) + s/wd sin(wd t)))
    sg, wd = b / (2 * m), math.sqrt(k / m - (b / (2 * m)) ** 2)
    worst = 0.0
    times = [float(line.split(",")[0]) for line in lines[1:]]
    t.check(all(abs(x - 0.01 * i) <= 1e-12 for i, x in enumerate(times)), "simulation rows every dt_out_s = 0.01 s")
    for line in lines[1:]:
        tt, _, fk = (float(x) for x in line.split(","))
        ref = 10 * (1 - math.exp(-sg * tt) * (math.cos(wd * tt) + sg / wd * math.sin(wd * tt)))
        worst = max(worst, abs(fk - ref))
    t.check(worst < 1e-5, "simulated spring force follows the closed-form step response (worst %g N)" % worst)
if os.path.isfile(os.path.join(out_dir, "frf.csv")):
    lines = open(os.path.join(out_dir, "frf.csv"), encoding="utf-8").read().splitlines()
    t.check(lines[0] == "f_hz,magnitude,phase_deg" and len(lines) == 201, "frf.csv header and 200 rows")
    first = [float(x) for x in lines[1].split(",")]
    t.check(abs(first[1] - 1.0) < 1e-4, "spring force per force is 1 at 0.01 Hz (got %r)" % first[1])

# ---- bad input --------------------------------------------------------------------------
LOC = re.compile(r"^[^:\n]+:\d+:\d+: \S+: .+\n$")


def bad(name, text, pattern, *args):
    path = write(name, text)
    rc, out, err = run(path, *args)
    t.check(rc == 2 and out == "" and LOC.match(err) is not None and re.search(pattern, err) is not None,
            "%s: exit 2, one located line matching %r (rc %d, %r)" % (name, pattern, rc, err))


bad("unknown_end.yaml", MSD.replace("- [j1, b]", "- [j1, bb]"), r"bonds\[3\]: names no element.*did you mean 'b'")
bad("one_bond.yaml", MSD.replace("  j1: {type: \"1\"}", "  j1: {type: \"1\"}\n  j2: {type: \"0\"}").replace(
    "  - [j1, b]", "  - [j1, b]\n  - [j1, j2]"), r"elements\.j2: a junction needs at least two bonds")
bad("conflict.yaml", "elements:\n  E1: {type: Se}\n  E2: {type: Se}\n  j: {type: '0'}\n  c: {type: C, compliance: 1}\n"
    "bonds:\n  - [E1, j]\n  - [E2, j]\n  - [j, c]\n", r":8:\d+: bonds\[1\]: causality conflict.*E2")
bad("unknown_key.yaml", MSD.replace("inertia: 2.0", "inertai: 2.0"), r"elements\.m\.inertai: unknown key.*did you mean 'inertia'")
bad("bad_output.yaml", MSD.replace("outputs: [m.f, k.e]", "outputs: [m.f, k.p]"), r"outputs\[1\]")
write("nosource.yaml", "elements:\n  m: {type: I, inertia: 1}\n  k: {type: C, compliance: 1}\n  j: {type: '1'}\n"
      "bonds: [[j, m], [j, k]]\n")
# no source and every storage element at rest: nothing drives the graph, refused at load
rc, out, err = run("nosource.yaml")
t.check(rc == 2 and out == "" and re.match(r"^nosource\.yaml:1:1: elements: the graph has no source", err)
        and err.count("\n") == 1, "a graph with no source and no initial state: exit 2 (%r)" % err)
# a free oscillation (an initial momentum) loads: its modes are an answer, a frequency response is not
write("free.yaml", "elements:\n  m: {type: I, inertia: 1, initial: 0.5}\n  k: {type: C, compliance: 1}\n  j: {type: '1'}\n"
      "bonds: [[j, m], [j, k]]\n")
rc, out, err = run("free.yaml", "--json")
t.check(rc == 0 and len(json.loads(out)["eigenvalues"]) == 2, "a free oscillator loads and gives its two eigenvalues (%r)" % err)
rc, out, err = run("free.yaml", "--frf", "u:m.f")
t.check(rc == 2 and out == "" and "no source" in err and err.count("\n") == 1, "--frf with no source: exit 2 (%r)" % err)
rc, out, err = run("msd.yaml", "--frf", "nosuch:m.f")
t.check(rc == 2 and "'nosuch' is not an input" in err and "force" in err, "--frf unknown input names the inputs (%r)" % err)
rc, out, err = run(os.path.join(ex, "flow_driven_inertia.yaml"), "--simulate")
t.check(rc == 2 and "elements.J" in err and "derivative causality" in err and "depends on V" in err
        and err.count("\n") == 1, "--simulate with derivative causality: exit 2 (%r)" % err)
rc, out, err = run(os.path.join(ex, "rigid_gear_derivative.yaml"), "--simulate")
t.check(rc == 0, "--simulate of the folded rigid gear (%r)" % err)
rc, out, err = run("msd.yaml", "--out", os.path.join(tmp, "conflict_out"), "--equations", "rtf")
t.check(rc == 2 and not os.path.exists(os.path.join(tmp, "conflict_out")), "bad option: exit 2, no output folder")

sys.exit(t.summary())
