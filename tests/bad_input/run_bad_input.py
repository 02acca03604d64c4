#!/usr/bin/env python3
"""Runs the bad-input corpus (cases.txt) against the real ptsim binary.

usage: run_bad_input.py PTSIM [BAD_INPUT_DIR]

For every case: exit code 2, exactly one non-empty line on stderr, nothing on stdout (no partial
output, JSON or text), stderr matches the case's regex, no sanitizer report, no crash or hang,
and an --out folder named by the case holds no file afterwards. Inputs too large or too
repetitive to commit (a > 4 MiB vehicle file, 10 000 nested brackets) are generated in a
temporary folder first. Two positive controls (base_ok.yaml, geometry_ok.yaml, from which the
broken vehicle files are derived) must pass `check`, so a case fails only by its own defect.
Every file under files/ must be used by some case. Prints "N passed, N failed".
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

SANITIZER_MARKS = ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:",
                   "UndefinedBehaviorSanitizer", "SUMMARY: ")
TIMEOUT_S = 120  # generous for ASan builds; a normal build answers every case in well under 1 s


def generate_inputs(tmp, files_dir):
    """Writes the generated inputs into tmp."""
    with open(os.path.join(files_dir, "base_ok.yaml"), encoding="utf-8") as f:
        base = f.read()
    # 4 MiB is the vehicle-file limit (PT_IO_MAX_YAML_BYTES); this is ~4.5 MiB of valid YAML
    pad = "# padding comment line, so that the file is larger than the limit\n"
    with open(os.path.join(tmp, "large.yaml"), "w", encoding="utf-8") as f:
        f.write(base)
        f.write(pad * (int(4.5 * 1024 * 1024) // len(pad)))
    with open(os.path.join(tmp, "deep_brackets.yaml"), "w", encoding="utf-8") as f:
        f.write("transmission:\n  gear_ratios: ")
        f.write("[" * 10000 + "1" + "]" * 10000 + "\n")
    with open(os.path.join(tmp, "deep_braces.yaml"), "w", encoding="utf-8") as f:
        f.write("vehicle: " + "{a: " * 10000 + "1" + "}" * 10000 + "\n")
    # 100 000 anchors and aliases: libyaml resolves each alias by a linear search of the
    # anchors, so this took minutes before the loader limited their number
    n = 100000
    with open(os.path.join(tmp, "anchor_alias_flood.yaml"), "w", encoding="utf-8") as f:
        f.write("description: [" + ", ".join("&a%d 0" % i for i in range(n)) + ", "
                + ", ".join("*a%d" % (n - 1) for _ in range(n)) + "]\n")
    # 4 MiB of empty mappings: ~1.4 million nodes, 388 MB and 2.7 s loaded before the loader
    # counted the nodes in its streaming pass (now refused at the 65 537th, in ~11 MB)
    with open(os.path.join(tmp, "empty_mappings_4mib.yaml"), "w", encoding="utf-8") as f:
        f.write("[" + ",".join(["{}"] * (4 * 1024 * 1024 // 3 - 2)) + "]\n")
    # just under the size limit: libyaml's scanner is quadratic in the flow depth, so this
    # took hours before the loader counted the nesting first
    with open(os.path.join(tmp, "deep_flow_4mib.yaml"), "w", encoding="utf-8") as f:
        f.write("[" * (4 * 1024 * 1024 - 16) + "\n")


def parse_cases(path):
    cases = []
    with open(path, encoding="utf-8") as f:
        for lineno, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            parts = [p.strip() for p in line.split(" | ", 2)]
            if len(parts) != 3 or not all(parts):
                raise SystemExit("%s:%d: expected 'NAME | ARGUMENTS | REGEX'" % (path, lineno))
            cases.append((lineno, parts[0], parts[1], parts[2]))
    return cases


def case_file(files_dir, name):
    hits = [n for n in os.listdir(files_dir)
            if os.path.isfile(os.path.join(files_dir, n)) and os.path.splitext(n)[0] == name]
    if len(hits) != 1:
        return None
    return hits[0]


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    ptsim = os.path.abspath(sys.argv[1])
    here = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else os.path.dirname(os.path.abspath(__file__))
    files_dir = os.path.join(here, "files")
    cases = parse_cases(os.path.join(here, "cases.txt"))
    tmp = tempfile.mkdtemp(prefix="ptsim_bad_input_")
    passed = failed = 0
    used = set()
    env = dict(os.environ)
    env.setdefault("ASAN_OPTIONS", "detect_leaks=1")
    try:
        generate_inputs(tmp, files_dir)
        # positive controls
        for ok in ("base_ok.yaml", "geometry_ok.yaml"):
            used.add(ok)
            r = subprocess.run([ptsim, "check", ok], cwd=files_dir, capture_output=True, text=True,
                               timeout=TIMEOUT_S, env=env)
            if r.returncode == 0 and r.stderr == "":
                passed += 1
            else:
                failed += 1
                print("FAIL control %s: exit %d, stderr %r" % (ok, r.returncode, r.stderr))
        names = set()
        for lineno, name, args, pattern in cases:
            problems = []
            if name in names:
                problems.append("duplicate case name")
            names.add(name)
            out_dir = os.path.join(tmp, "out_" + name)
            if "{file}" in args:
                fn = case_file(files_dir, name)
                if fn is None:
                    problems.append("no single file files/%s.*" % name)
                    fn = name
                used.add(fn)
            else:
                fn = ""
            argv = [a.replace("{file}", fn).replace("{files}", files_dir).replace("{tmp}", tmp)
                    .replace("{out}", out_dir) for a in shlex.split(args)]
            for a in argv:  # inputs named by other cases' files count as used
                if os.path.isfile(os.path.join(files_dir, a)):
                    used.add(a)
            try:
                r = subprocess.run([ptsim] + argv, cwd=files_dir, capture_output=True, timeout=TIMEOUT_S, env=env)
                stdout = r.stdout.decode("utf-8", "replace")
                stderr = r.stderr.decode("utf-8", "replace")
                rc = r.returncode
            except subprocess.TimeoutExpired:
                stdout, stderr, rc = "", "", None
                problems.append("timed out after %d s" % TIMEOUT_S)
            if rc is not None:
                if rc != 2:
                    problems.append("exit code %s, expected 2" % rc)
                lines = stderr.splitlines()
                if len(lines) != 1 or not lines[0].strip() or not stderr.endswith("\n"):
                    problems.append("stderr is not exactly one non-empty line")
                if stdout:
                    problems.append("stdout is not empty: %r" % stdout[:200])
                if any(m in stderr for m in SANITIZER_MARKS):
                    problems.append("sanitizer report")
                first = lines[0] if lines else ""
                if not re.search(pattern, first):
                    problems.append("stderr does not match /%s/" % pattern)
                if any(ord(ch) < 0x20 and ch != "\t" for ch in first):
                    problems.append("control character in the message")
            if "{out}" in args and os.path.isdir(out_dir):
                left = [os.path.join(d, f) for d, _, fs in os.walk(out_dir) for f in fs]
                if left:
                    problems.append("--out folder holds files: %s" % ", ".join(left))
            if problems:
                failed += 1
                print("FAIL %s (cases.txt:%d): %s" % (name, lineno, "; ".join(problems)))
                print("     ptsim %s" % " ".join(shlex.quote(a) for a in argv))
                print("     stderr: %s" % stderr.strip()[:2000])
            else:
                passed += 1
        # every committed input belongs to a case
        for d, _, fs in os.walk(files_dir):
            for f in fs:
                rel = os.path.relpath(os.path.join(d, f), files_dir)
                if rel.startswith("maps" + os.sep):
                    continue  # map files are used through the vehicle files that name them
                if rel not in used:
                    failed += 1
                    print("FAIL files/%s is used by no case" % rel)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
