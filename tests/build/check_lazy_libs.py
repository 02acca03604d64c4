#!/usr/bin/env python3
"""check_lazy_libs.py PTSIM SOURCE_DIR OUT_DIR - LAPACKE, PLplot, SQLite and GSL are loaded on
first use only.

ptsim must not load LAPACK (and the BLAS behind it), PLplot, or the sweeps' SQLite and GSL when
it starts: together they cost more
start-up time than most commands take (docs/architecture.md). The loader's trace (LD_DEBUG=files)
lists every library a process loads, at start or by dlopen. Checked:
  - `ptsim --version` and a cycle run with --json load neither;
  - a command that needs eigenvalues (bondgraph --linear) loads LAPACKE on demand, and
    one that draws (run --out) loads PLplot on demand, and both still give their results;
  - a Latin-hypercube sweep loads GSL and SQLite on demand and writes its database;
  - the executable and its libraries do not list any of them as dependencies (ldd)."""
import os, subprocess, sys

ptsim, src, out = sys.argv[1], sys.argv[2], sys.argv[3]
data = os.path.join(src, 'data')
graph = os.path.join(src, 'examples', 'bondgraph', 'mass_spring_damper.yaml')
LAPACK = ('liblapacke', 'libopenblas', 'liblapack.so', 'libblas.so')
PLPLOT = ('libplplot',)
APP = ('libsqlite3', 'libgsl')
errors = []

def loaded(args):
    env = dict(os.environ, LD_DEBUG='files')
    p = subprocess.run([ptsim] + args, capture_output=True, text=True, env=env)
    libs = set()
    for line in p.stderr.splitlines():
        if 'file=' in line and ('needed by' in line or 'dynamically loaded by' in line):
            libs.add(line.split('file=')[1].split()[0])
    return p.returncode, libs

def has(libs, names):
    return sorted(l for l in libs if any(n in l for n in names))

veh = os.path.abspath(os.path.join(data, 'vehicles', 'compact_gasoline.yaml'))
for args in (['--version'], ['run', veh, '--cycle', 'udds', '--json']):
    rc, libs = loaded(args)
    if rc != 0: errors.append('%s: exit %d' % (' '.join(args), rc))
    bad = has(libs, LAPACK + PLPLOT + APP)
    if bad: errors.append('%s loads %s at start' % (' '.join(args[:1]), ', '.join(bad)))

rc, libs = loaded(['bondgraph', graph, '--linear', '--json'])
if rc != 0: errors.append('bondgraph --linear: exit %d' % rc)
if not has(libs, ('liblapacke',)): errors.append('bondgraph --linear did not load LAPACKE (its eigenvalues need it)')
rc, libs = loaded(['run', veh, '--cycle', 'udds', '--json', '--out', os.path.join(out, 'lazy_run')])
if rc != 0: errors.append('run --out: exit %d' % rc)
if not has(libs, PLPLOT): errors.append('run --out did not load PLplot (it draws the trace)')
if not os.path.exists(os.path.join(out, 'lazy_run', 'run_speed.svg')):
    errors.append('run --out wrote no SVG')

# a Latin-hypercube sweep loads GSL (its designs) and SQLite (its database) on demand
spec = os.path.join(out, 'lazy_sweep.yaml')
with open(spec, 'w') as f:
    f.write('vehicle: %s\nparameters:\n  vehicle.mass_kg: {from: 1200, to: 1300}\n'
            'design: {type: latin_hypercube, n: 2, seed: 1}\nanalyses:\n  - cycle: udds\noutputs: [fuel_l_per_100km]\n' % veh)
db = os.path.join(out, 'lazy_sweep.sqlite')
for p in (db, db + '.partial'):
    if os.path.exists(p): os.remove(p)
rc, libs = loaded(['sweep', spec, '--out', db])
if rc != 0: errors.append('sweep: exit %d' % rc)
for n in APP:
    if not has(libs, (n,)): errors.append('sweep did not load %s' % n)
if not os.path.exists(db): errors.append('sweep wrote no database')

exe_dir = os.path.dirname(os.path.abspath(ptsim))
for f in [ptsim] + [os.path.join(exe_dir, n) for n in os.listdir(exe_dir) if n.startswith('libptsim_') and '.so' in n]:
    deps = subprocess.run(['ldd', f], capture_output=True, text=True).stdout
    bad = [n for n in LAPACK + PLPLOT + APP if n in deps]
    if bad: errors.append('%s depends on %s at load time' % (os.path.basename(f), ', '.join(bad)))

for e in errors: print(e)
print('lazy libraries: %d problems' % len(errors))
sys.exit(1 if errors else 0)
