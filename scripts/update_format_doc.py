#!/usr/bin/env python3
"""Rewrites the key reference of docs/vehicle-format.md (between the BEGIN/END KEYS markers)
from `ptsim format --json`, so the doc lists exactly the keys the loader accepts with the
defaults it loads (the def tables generate both). tests/cli/test_docs.py checks the result.
usage: scripts/update_format_doc.py build/ptsim [--check]"""
import json, os, subprocess, sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
doc = os.path.join(root, "docs", "vehicle-format.md")
BEGIN, END = "<!-- BEGIN KEYS -->", "<!-- END KEYS -->"


def rows(ptsim):
    keys = json.loads(subprocess.run([ptsim, "format", "--json"], capture_output=True, text=True,
                                     check=True).stdout)["keys"]
    out = ["| key | meaning | unit | default | allowed |", "|---|---|---|---|---|"]
    for k in keys:
        default = "**required**" if k["required"] and k["default"] in ("required", "-", "") else k["default"]
        allowed = " \\| ".join(k["choices"].split("|")) if k.get("choices") else k["range"]
        out.append(f"| `{k['key']}` | {k['meaning']} | {k['unit']} | {default} | {allowed} |")
    return out


def reference(text):
    head, rest = text.split(BEGIN)
    body, tail = rest.split(END)
    return head, body.strip("\n").split("\n"), tail


if __name__ == "__main__":
    text = open(doc).read()
    head, _, tail = reference(text)
    new = rows(sys.argv[1])
    if len(sys.argv) > 2 and sys.argv[2] == "--check":
        sys.exit(0 if reference(text)[1] == new else 1)
    open(doc, "w").write(head + BEGIN + "\n" + "\n".join(new) + "\n" + END + tail)
    print(f"{len(new) - 2} keys written to {doc}")
