#!/usr/bin/env python3
"""check_exports.py SRC_DIR LIB... [--internal ARCHIVE...] - the shared libraries export exactly
the public API, and everything else carries the one internal prefix.

Every function and object declared at file scope in include/pt/*.h must carry PT_API (else a
program linking the shared library cannot use it), and the libraries must export nothing else
(internal functions shared between the library's files stay hidden). Every other global symbol
defined in the library's objects (the static archives given after --internal) is internal and
must be named pti_*, except in the lazy-binding objects (*_lazy.c), whose forwarders carry the
names of the library functions they stand for (LAPACKE_*, PLplot's c_pl*). Reads the symbol
tables with nm."""
import re, subprocess, sys, glob, os

def strip_comments(s):
    s = re.sub(r'/\*.*?\*/', lambda m: ' ' * 0 + '\n' * m.group(0).count('\n'), s, flags=re.S)
    return re.sub(r'//[^\n]*', '', s)

def top_level_statements(src):
    """statements at brace depth 0, with static inline function bodies and extern "C" left out"""
    out, depth = [], 0
    lines = re.sub(r'\\\n', ' ', src).split('\n')   # preprocessor continuation lines joined
    text = '\n'.join(l for l in lines if not l.lstrip().startswith('#'))
    text = text.replace('extern "C" {', '')
    buf, fn_body = '', False
    for c in text:
        if c == '{':
            if depth == 0: fn_body = buf.rstrip().endswith(')')
            depth += 1
        elif c == '}':
            depth -= 1
            if depth < 0:       # the closing brace of extern "C"
                depth = 0; buf = ''; continue
            if depth == 0 and fn_body:
                buf = ''; continue
        if depth == 0 and c != '}':
            buf += c
            if c == ';':
                out.append(buf.strip()); buf = ''
        elif depth == 0:
            buf += c
    return out

def main():
    src_dir, args = sys.argv[1], sys.argv[2:]
    internal = args[args.index('--internal') + 1:] if '--internal' in args else []
    libs = args[:args.index('--internal')] if '--internal' in args else args
    declared, errors = set(), []
    for h in sorted(glob.glob(os.path.join(src_dir, 'include', 'pt', '*.h'))):
        for st in top_level_statements(strip_comments(open(h).read())):
            st1 = ' '.join(st.split())
            if st1.startswith('typedef') or re.match(r'(struct|enum|union)\s+\w+\s*\{', st1) or '{' in st1:
                continue
            m = re.search(r'\b(\w+)\s*\((?!\s*\*)', st1)
            m_obj = re.match(r'(?:PT_API\s+)?extern\s+.*?\b(\w+)\s*(\[[^\]]*\])?\s*;$', st1)
            name = m.group(1) if m else (m_obj.group(1) if m_obj else None)
            if not name:
                continue
            if st1.startswith('static'):
                continue
            if not st1.startswith('PT_API'):
                errors.append('%s: %s: declared without PT_API' % (os.path.basename(h), name))
                continue
            declared.add(name)
    exported = set()
    for lib in libs:
        out = subprocess.run(['nm', '-D', '--defined-only', lib], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[1] in 'TDRBtdrbVWvwiu' and not parts[2].startswith('_'):
                exported.add(parts[2])
    for n in sorted(exported - declared):
        errors.append('exported but not in the public headers: %s' % n)
    for n in sorted(declared - exported):
        errors.append('declared PT_API but not exported (not defined?): %s' % n)
    for lib in internal:
        out = subprocess.run(['nm', '--defined-only', '-g', lib], capture_output=True, text=True, check=True).stdout
        member = ''
        for line in out.splitlines():
            if line.endswith(':'):
                member = line[:-1]
                continue
            parts = line.split()
            if member.endswith('_lazy.c.o'):
                continue
            if len(parts) == 3 and parts[2] not in exported and not parts[2].startswith(('pti_', '_')):
                errors.append('internal symbol without the pti_ prefix: %s (%s)' % (parts[2], os.path.basename(lib)))
    for e in errors:
        print(e)
    print('%d public symbols, %d exported, %d problems' % (len(declared), len(exported), len(errors)))
    return 1 if errors else 0

sys.exit(main())
