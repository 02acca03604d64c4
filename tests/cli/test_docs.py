#!/usr/bin/env python3
"""The docs agree with the code: every key of `ptsim format` is in docs/vehicle-format.md's
reference with the default and range it prints, the annotated example of that page loads, every command of `ptsim --help` has a
section in docs/cli.md, and the README shows the two quick-start commands."""
import json, os, re, subprocess, sys, tempfile

ptsim = os.path.abspath(sys.argv[1])
src = os.environ.get("PTSIM_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
passed = failed = 0

def check(name, cond, detail=""):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print(f"FAIL {name} {detail}")

fmt = open(os.path.join(src, "docs", "vehicle-format.md")).read()
keys = json.loads(subprocess.run([ptsim, "format", "--json"], capture_output=True, text=True).stdout)["keys"]
check("format lists keys", len(keys) > 50)
for k in keys:
    check("key documented: " + k["key"], f"| `{k['key']}` |" in fmt, "(run scripts/update_format_doc.py build/ptsim)")
# the whole reference, row by row, is what `ptsim format` prints now (defaults included)
r = subprocess.run([sys.executable, os.path.join(src, "scripts", "update_format_doc.py"), ptsim, "--check"])
check("vehicle-format.md reference matches `ptsim format`", r.returncode == 0,
      "(run scripts/update_format_doc.py build/ptsim)")

example = re.search(r"```yaml\n(.*?)```", fmt, re.S).group(1)
example = example.replace("../components/", os.path.join(src, "data", "components") + "/")
with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
    f.write(example)
r = subprocess.run([ptsim, "check", f.name], capture_output=True, text=True)
os.unlink(f.name)
check("annotated example of vehicle-format.md loads", r.returncode == 0, r.stderr)

cli = open(os.path.join(src, "docs", "cli.md")).read()
helptext = subprocess.run([ptsim, "--help"], capture_output=True, text=True).stdout
commands = re.findall(r"^  (\S+)\s{2,}", helptext, re.M)
check("help lists commands", len(commands) >= 3)
for c in commands:
    check("docs/cli.md has a section for " + c, re.search(r"^## ptsim " + re.escape(c) + r"\b", cli, re.M) is not None)

readme = open(os.path.join(src, "README.md")).read()
check("README shows make demo", "make demo" in readme)
check("README shows make test", "make test" in readme)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
