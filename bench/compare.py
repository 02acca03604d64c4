#!/usr/bin/env python3
"""compare.py BEFORE_BUILD AFTER_BUILD [ROUNDS] - the same benchmarks from two builds, alternated.

Runs every bench/bench_* binary found in both build trees ROUNDS times (default 5), alternating
before / after so that both see the same state of a noisy machine, and prints for each result
line the median of its per-round medians, before and after, and their ratio. Each binary runs
with its own build's libraries (LD_LIBRARY_PATH). BENCH_CPU=N pins every run to CPU N.
Use it to record a change's before/after figures in bench/RESULTS.md in one run."""
import os, re, statistics, subprocess, sys

LINE = re.compile(r'^(.*?)\s+median\s+([0-9.]+)\s+(\S+)')

def run(build, name):
    env = dict(os.environ, LD_LIBRARY_PATH=os.path.abspath(build))
    cmd = [os.path.join(build, 'bench', name)]
    if os.environ.get('BENCH_CPU'):
        cmd = ['taskset', '-c', os.environ['BENCH_CPU']] + cmd
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
    res, last = {}, ''
    for line in out.splitlines():
        m = LINE.match(line)
        if not m:
            continue
        key = m.group(1).strip()
        if key.startswith('same,'):
            key = last + ' / ' + key
        else:
            last = key
        res[key] = (float(m.group(2)), m.group(3))
    return res

def main():
    if len(sys.argv) < 3:
        print(__doc__.strip().split('\n')[0], file=sys.stderr)
        return 2
    before, after = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    names = sorted(set(os.listdir(os.path.join(before, 'bench'))) & set(os.listdir(os.path.join(after, 'bench'))))
    names = [n for n in names if n.startswith('bench_') and os.access(os.path.join(after, 'bench', n), os.X_OK)]
    print('| benchmark | before | after | after / before |')
    print('|---|---|---|---|')
    for name in names:
        acc = {}
        for r in range(rounds):
            for side, build in (('before', before), ('after', after)):
                for key, (v, unit) in run(build, name).items():
                    acc.setdefault(key, {'before': [], 'after': [], 'unit': unit})[side].append(v)
        for key, d in acc.items():
            if not d['before'] or not d['after']:
                continue
            b, a = statistics.median(d['before']), statistics.median(d['after'])
            print('| %s: %s | %.4g %s | %.4g %s | %.3f |' % (name, key, b, d['unit'], a, d['unit'], a / b if b else float('nan')))
        sys.stdout.flush()
    return 0

sys.exit(main())
