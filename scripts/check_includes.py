#!/usr/bin/env python3
"""Layers without cycles: checks the include graph of include/pt and src, and the call graph of
the library's source files.

1. Headers (and the .inc fragments a source includes) must not include each other in a circle:
   every header's includes, followed transitively, never lead back to it.
2. A header must not forward-declare a struct that a header including it defines (the circle
   that a forward declaration hides: pt_fastsim.h naming struct pt_vehicle_def while
   pt_vehicle.h includes pt_fastsim.h).
3. No two source files of the library may depend on each other: when a.c calls a function that
   b.c defines and b.c calls one that a.c defines, the pair is reported (today's layering puts the
   caller above the callee; a pair in a circle means a declaration lives on the wrong side).

usage: scripts/check_includes.py [ROOT]     exit 0 when clean, 1 with one line per problem
"""
import os
import re
import sys

root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def files(*dirs, exts):
    for d in dirs:
        for base, _, names in os.walk(os.path.join(root, d)):
            for n in sorted(names):
                if n.endswith(exts):
                    yield os.path.relpath(os.path.join(base, n), root)


def resolve(src, inc):
    """The repository path a quoted include of src names, or None (a system or generated file)."""
    for cand in (os.path.join(os.path.dirname(src), inc), os.path.join("include", inc), os.path.join("src/io", inc)):
        cand = os.path.normpath(cand)
        if os.path.isfile(os.path.join(root, cand)):
            return cand
    return None


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def include_graph():
    graph = {}
    for f in files("include", "src", exts=(".h", ".inc", ".c")):
        text = strip_comments(open(os.path.join(root, f), encoding="utf-8", errors="replace").read())
        graph[f] = [r for r in (resolve(f, i) for i in INCLUDE_RE.findall(text)) if r]
    return graph


def header_cycles(graph):
    """Cycles among headers and fragments, each reported once as a path a -> b -> ... -> a."""
    nodes = [n for n in graph if not n.endswith(".c")]
    found, seen_cycles = [], set()
    state = {}

    def visit(n, stack):
        state[n] = 1
        stack.append(n)
        for m in graph.get(n, []):
            if m.endswith(".c"):
                continue
            if state.get(m) == 1:
                cyc = stack[stack.index(m):] + [m]
                key = frozenset(cyc)
                if key not in seen_cycles:
                    seen_cycles.add(key)
                    found.append(cyc)
            elif m not in state:
                visit(m, stack)
        stack.pop()
        state[n] = 2

    for n in sorted(nodes):
        if n not in state:
            visit(n, [])
    return found


STRUCT_DEF_RE = re.compile(r"\bstruct\s+(\w+)\s*\{")
STRUCT_FWD_RE = re.compile(r"^\s*struct\s+(\w+)\s*;", re.M)


def hidden_cycles(graph):
    """(header, struct, defining header) where the defining header includes the forward-declaring one."""
    texts = {f: strip_comments(open(os.path.join(root, f), encoding="utf-8").read()) for f in graph if f.endswith(".h")}
    where = {}
    for f, t in texts.items():
        for s in STRUCT_DEF_RE.findall(t):
            where.setdefault(s, f)

    def reaches(a, b, seen=None):
        seen = seen if seen is not None else set()
        for m in graph.get(a, []):
            if m == b:
                return True
            if m not in seen:
                seen.add(m)
                if reaches(m, b, seen):
                    return True
        return False

    out = []
    for f, t in sorted(texts.items()):
        for s in STRUCT_FWD_RE.findall(t):
            d = where.get(s)
            if d and d != f and reaches(d, f):
                out.append((f, s, d))
    return out


DEF_RE = re.compile(r"^(?!static\b)(?!typedef\b)[A-Za-z_][\w \t\*]*?\b([a-z_]\w*)\s*\(([^;{}]*)\)\s*\{", re.M)
IDENT_RE = re.compile(r"\b([A-Za-z_]\w*)\s*\(")


def call_pairs():
    """Pairs of library sources (src/) that call functions defined in each other."""
    defined, text_of = {}, {}
    for f in files("src", exts=(".c",)):
        text = strip_comments(open(os.path.join(root, f), encoding="utf-8", errors="replace").read())
        # fragments are part of the source that includes them
        for inc in INCLUDE_RE.findall(text):
            r = resolve(f, inc)
            if r and r.endswith(".inc"):
                text += strip_comments(open(os.path.join(root, r), encoding="utf-8").read())
        text_of[f] = text
        for m in DEF_RE.finditer(text):
            defined.setdefault(m.group(1), f)
    uses = {}
    for f, text in text_of.items():
        uses[f] = {defined[i] for i in IDENT_RE.findall(text) if i in defined and defined[i] != f}
    pairs = []
    for a in sorted(uses):
        for b in sorted(uses[a]):
            if a < b and a in uses.get(b, set()):
                pairs.append((a, b))
    return pairs


def main():
    problems = []
    graph = include_graph()
    for cyc in header_cycles(graph):
        problems.append("header cycle: " + " -> ".join(cyc))
    for f, st, d in hidden_cycles(graph):
        problems.append(f"hidden header cycle: {f} forward-declares struct {st}, defined in {d}, which includes {f}")
    for a, b in call_pairs():
        problems.append(f"source files in a circle: {a} and {b} call functions defined in each other")
    for p in problems:
        print(p)
    if not problems:
        print("include graph: no header cycles, no source files in a circle")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
