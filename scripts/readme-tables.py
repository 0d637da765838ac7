#!/usr/bin/env python3
"""The README's two reference tables, made from the binary so they cannot drift from it:
the `render` flags (from `octocloud render --help`, whose settings' help comes from the field
tables) and the scene-file keys (`octocloud scene-keys`, the tables themselves).

  scripts/readme-tables.py OCTOCLOUD [README] --check   exit 1 naming the table that differs
  scripts/readme-tables.py OCTOCLOUD [README] --write   rewrite the tables in place

Each table sits between `<!-- NAME begin -->` and `<!-- NAME end -->` lines in the README.
"""
import re
import subprocess
import sys


def flags_table(exe):
    out = subprocess.run([exe, "render", "--help"], check=True, capture_output=True,
                         text=True).stdout
    rows = ["| flag | meaning | unit | range or choices | default |",
            "| --- | --- | --- | --- | --- |"]
    for line in out.splitlines():
        m = re.match(r"^\s+(--[\w-]+)(?: (\w+))?\s{2,}(\S.*)$", line)
        if not m or m.group(1) == "--help":
            continue
        flag, kind, text = m.group(1), m.group(2), m.group(3)
        unit = rng = default = ""
        at = text.rfind(" (")
        if at > 0 and text.endswith(")") and "default " in text[at:]:
            parts = text[at + 2:-1].split("; ")
            text = text[:at]
            for p in parts:
                if p.startswith("default "):
                    default = p[len("default "):]
                elif p.startswith(("in ", "> ", ">= ", "< ", "<= ")) or " | " in p:
                    rng = p
                else:
                    unit = p
        shown = flag + (" " + kind if kind else "")
        cells = [f"`{shown}`", text, unit, rng, f"`{default}`" if default else ""]
        rows.append("| " + " | ".join(c.replace("|", "\\|") if i else c
                                      for i, c in enumerate(cells)) + " |")
    return "\n".join(rows) + "\n"


def keys_table(exe):
    return subprocess.run([exe, "scene-keys"], check=True, capture_output=True,
                          text=True).stdout


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    mode = "--write" if "--write" in sys.argv else "--check"
    exe = args[0]
    readme = args[1] if len(args) > 1 else "README.md"
    text = open(readme, encoding="utf-8").read()
    bad = []
    for name, table in (("render-flags", flags_table(exe)), ("scene-keys", keys_table(exe))):
        pattern = re.compile(r"(<!-- %s begin -->\n)(.*?)(<!-- %s end -->)" % (name, name), re.S)
        m = pattern.search(text)
        if not m:
            bad.append(f"{readme} has no <!-- {name} begin --> ... <!-- {name} end --> block")
            continue
        if m.group(2) != table:
            if mode == "--write":
                text = text[:m.start(2)] + table + text[m.end(2):]
            else:
                old = m.group(2).splitlines()
                new = table.splitlines()
                first = next((i for i, (a, b) in enumerate(zip(old, new)) if a != b),
                             min(len(old), len(new)))
                bad.append(f"{readme}: the {name} table differs from {exe}'s at row {first + 1}:"
                           f"\n  README: {old[first] if first < len(old) else '(none)'}"
                           f"\n  binary: {new[first] if first < len(new) else '(none)'}"
                           f"\n  (scripts/readme-tables.py {exe} {readme} --write)")
    if mode == "--write":
        open(readme, "w", encoding="utf-8").write(text)
    for b in bad:
        print(b)
    if bad:
        sys.exit(1)
    print(f"{readme}: the render-flags and scene-keys tables match {exe}")


main()
