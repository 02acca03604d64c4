#!/usr/bin/env python3
"""check_sources.py SRC_DIR - every .c file under src/ and cli/ is listed in cmake/sources.cmake,
and every listed file exists (the build lists its sources per domain instead of globbing them,
so a file left out would silently not be compiled)."""
import os, re, sys

root = sys.argv[1]
text = open(os.path.join(root, 'cmake', 'sources.cmake')).read()
listed = set(re.findall(r'\$\{PROJECT_SOURCE_DIR\}/(\S+?\.c)\)?\s', text + '\n'))
on_disk = set()
for top in ('src', 'cli'):
    for d, _, files in os.walk(os.path.join(root, top)):
        for f in files:
            if f.endswith('.c'):
                on_disk.add(os.path.relpath(os.path.join(d, f), root))
problems = ['not listed in cmake/sources.cmake: ' + f for f in sorted(on_disk - listed)]
problems += ['listed but missing: ' + f for f in sorted(listed - on_disk)]
for p in problems:
    print(p)
print('%d sources listed, %d on disk, %d problems' % (len(listed), len(on_disk), len(problems)))
sys.exit(1 if problems else 0)
