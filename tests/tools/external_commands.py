#!/usr/bin/env python3
"""Every external command the tests and scripts call is installed by scripts/setup.sh.

  external_commands.py REPO_ROOT [--list]

Scans the shell scripts, CMake test files and Python helpers that the suite and the documented
commands run (tests/, scripts/ except scripts/device/, which runs on the GPU machine, and
bench/) for the commands they invoke: the first word of each simple command, `command -v X`
probes, find_program() names and subprocess argument lists. Then checks, against
scripts/commands.txt (command, Debian package, required|optional, who calls it) and
scripts/packages.txt (what setup.sh installs):

  1. every command found is a shell builtin or keyword, a function of its own file, a project
     path, or a row of commands.txt (else: "FILE:LINE calls 'X', which commands.txt lacks");
  2. every required row's package is in packages.txt or is part of every Debian system
     (Essential: yes or Priority: required, as dpkg reports it);
  3. where a command is installed here, dpkg says it comes from the package its row names;
  4. every file that calls an optional command probes it with `command -v X` first (so it can
     skip cleanly when X is missing), and no file probes a required command only to skip.

Exit 0 when all hold, 1 with one line per finding otherwise. --list prints what was found.
"""
import os
import re
import shutil
import subprocess
import sys

BUILTINS = set("""
. : [ [[ ]] alias bg bind break builtin caller cd command compgen complete continue declare dirs
disown echo enable eval exec exit export false fc fg getopts hash help history jobs kill let local
logout mapfile popd printf pushd pwd read readarray readonly return set shift shopt source suspend
test times trap true type typeset ulimit umask unalias unset wait
if then else elif fi case esac for select while until do done in function time coproc { } ! ((
""".split())
# Words that stand before the command they run.
PREFIXES = {"exec", "env", "nohup", "sudo", "time", "builtin", "then", "do", "else", "elif", "if",
            "while", "until", "!", "{", "(", "nice", "xargs"}
WORD = re.compile(r"^[A-Za-z][A-Za-z0-9_.+-]*$")


def strip_comment(line):
    """The line without a trailing # comment (outside quotes; good enough for our scripts)."""
    out, quote = [], None
    for i, c in enumerate(line):
        if quote:
            if c == quote and (i == 0 or line[i - 1] != "\\"):
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t;"):
            break
        out.append(c)
    return "".join(out)


def shell_commands(path):
    """(line number, command, probed) for each simple command of a shell script."""
    raw_lines = open(path, encoding="utf-8").read().split("\n")
    # Here-documents are data (an embedded Python program, say): their bodies become blank.
    heredoc = None
    for i, raw in enumerate(raw_lines):
        if heredoc is not None:
            raw_lines[i] = ""
            if raw.strip() == heredoc:
                heredoc = None
            continue
        m = re.search(r"<<-?\s*['\"]?([A-Za-z_]+)['\"]?", raw)
        if m:
            heredoc = m.group(1)
    text = "\n".join(raw_lines)
    # One pass over the characters: comments dropped, each quoted string replaced by Q (a newline
    # inside one becomes a line continuation), commands started by $( inside double quotes kept.
    found, out, i, n = [], [], 0, len(text)
    line_no = 1
    while i < n:
        c = text[i]
        if c == "\\" and i + 1 < n:
            out.append(text[i:i + 2])
            line_no += text[i + 1] == "\n"
            i += 2
        elif c == "#" and (i == 0 or text[i - 1] in " \t\n;"):
            while i < n and text[i] != "\n":
                i += 1
        elif c in "'\"":
            j = i + 1
            while j < n and text[j] != c:
                if c == '"' and text[j] == "\\":
                    j += 2
                elif c == '"' and text.startswith("$(", j):
                    # A command substitution inside double quotes: its first word is a command,
                    # and its own quotes do not end the string.
                    m = re.match(r"\$\(\s*([A-Za-z][A-Za-z0-9_.+-]*)", text[j:])
                    if m and not text.startswith("$((", j):
                        found.append((line_no + text.count("\n", i, j), m.group(1), False))
                    depth, j = 1, j + 2
                    while j < n and depth:
                        depth += {"(": 1, ")": -1}.get(text[j], 0)
                        j += 1
                else:
                    j += 1
            body = text[i + 1:j]
            out.append(" Q" + "\\\n" * body.count("\n") + " ")
            line_no += body.count("\n")
            i = j + 1
        else:
            out.append(c)
            line_no += c == "\n"
            i += 1
    lines = "".join(out).split("\n")
    functions = set()
    for line in lines:
        fm = re.match(r"\s*(?:function\s+)?([A-Za-z_][A-Za-z0-9_-]*)\s*\(\)", line)
        if fm:
            functions.add(fm.group(1))
    continued, in_case, in_array = False, 0, False
    for no, line in enumerate(lines, 1):
        starts_command = not continued and not in_array
        continued = line.rstrip().endswith("\\")
        # Arithmetic, parameter expansions and array literals hold no commands.
        while re.search(r"\$?\(\(", line):  # arithmetic, nested parentheses and all
            k = re.search(r"\$?\(\(", line).start()
            depth, j = 0, k + (line[k] == "$")
            while j < len(line):
                depth += {"(": 1, ")": -1}.get(line[j], 0)
                j += 1
                if depth == 0:
                    break
            line = line[:k] + " Q " + line[j:]
        line = re.sub(r"\$\{[^{}]*\}", "Q", line)
        if in_array:
            if ")" in line:
                in_array = False
                line = line[line.index(")") + 1:]
            else:
                continue
        line = re.sub(r"\b[A-Za-z_][A-Za-z0-9_]*\+?=\([^()]*\)", " Q ", line)
        am = re.search(r"\b[A-Za-z_][A-Za-z0-9_]*\+?=\(", line)
        if am:
            in_array = True
            line = line[:am.start()]
        if re.search(r"\bcase\b.*\bin\s*$", line):
            in_case += 1
        elif re.match(r"\s*esac\b", line):
            in_case = max(0, in_case - 1)
        elif in_case:
            line = re.sub(r"^\s*[^()$]*\)", " ", line)  # a case pattern
        for probe in re.finditer(r"command\s+-v\s+([A-Za-z][A-Za-z0-9_.+-]*)", line):
            if probe.group(1) != "Q":
                found.append((no, probe.group(1), True))
        segments = re.split(r"\$\(|`|;|\|\||&&|\||&|\(|\)|\bthen\b|\bdo\b|\belse\b", line)
        for k, seg in enumerate(segments):
            if k == 0 and not starts_command:
                continue
            words = seg.split()
            # Skip assignments, redirections and the words that run another command.
            while words and (re.match(r"^[A-Za-z_][A-Za-z0-9_]*(\[[^]]*\])?\+?=", words[0])
                             or words[0] in PREFIXES or re.match(r"^\d*[<>]", words[0])):
                if words[0] == "env":
                    words = words[1:]
                    while words and (words[0].startswith("-") or "=" in words[0]):
                        words = words[2:] if words[0] == "-u" else words[1:]
                    continue
                words = words[1:]
            if words and words[0] == "timeout":
                words = words[1:]
                while words and (words[0].startswith("-") or re.match(r"^\d", words[0])):
                    words = words[1:]
            if not words:
                continue
            w = words[0]
            if w == "command" and len(words) > 1 and words[1] == "-v":
                continue
            if w in BUILTINS or w in functions or not WORD.match(w) or w == "Q":
                continue
            found.append((no, w, False))
    return [(no, w, probed) for no, w, probed in found if w not in BUILTINS and w not in functions]


def cmake_commands(path):
    found = []
    for no, line in enumerate(open(path, encoding="utf-8").read().split("\n"), 1):
        line = strip_comment(line)
        for m in re.finditer(r"find_program\(\s*\w+\s+(?:NAMES\s+)?([A-Za-z][A-Za-z0-9_.+-]*)", line):
            found.append((no, m.group(1), True))
        for m in re.finditer(r"COMMAND\s+([A-Za-z][A-Za-z0-9_.+-]*)", line):
            found.append((no, m.group(1), False))
    return found


def python_commands(path):
    found = []
    text = open(path, encoding="utf-8").read()
    for m in re.finditer(r"subprocess\.\w+\(\s*\[\s*['\"]([A-Za-z][A-Za-z0-9_.+-]*)['\"]", text):
        found.append((text.count("\n", 0, m.start()) + 1, m.group(1), False))
    for m in re.finditer(r"shutil\.which\(\s*['\"]([A-Za-z][A-Za-z0-9_.+-]*)['\"]", text):
        found.append((text.count("\n", 0, m.start()) + 1, m.group(1), True))
    return found


def scanned_files(root):
    for top in ("tests", "scripts", "bench", ".ci"):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            rel = os.path.relpath(dirpath, root)
            if rel.startswith(os.path.join("scripts", "device")) or "/results" in rel or "/data" in rel:
                dirnames[:] = []
                continue
            for f in sorted(filenames):
                p = os.path.join(dirpath, f)
                if f.endswith(".sh") or f == "run":
                    yield p, shell_commands
                elif f.endswith(".cmake") or f == "CMakeLists.txt":
                    yield p, cmake_commands
                elif f.endswith(".py"):
                    yield p, python_commands


def read_table(path):
    rows = {}
    for no, line in enumerate(open(path, encoding="utf-8"), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split(None, 3)
        if len(parts) < 3 or parts[2] not in ("required", "optional", "project"):
            raise SystemExit(f"{path}:{no}: want 'command package required|optional|project [who]'")
        rows[parts[0]] = (parts[1], parts[2])
    return rows


def read_packages(path):
    return {l.split("#", 1)[0].strip() for l in open(path, encoding="utf-8")} - {""}


def dpkg_field(package, field):
    try:
        return subprocess.run(["dpkg-query", "-W", "-f=${" + field + "}", package],
                              capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def owners_of(commands):
    """{command: Debian packages owning it here} for the installed ones, in one dpkg call: the
    name on PATH and the file it links to (usrmerge: /bin is /usr/bin)."""
    candidates = {}
    for cmd in commands:
        path = shutil.which(cmd)
        if not path:
            continue
        for p in (path, os.path.realpath(path)):
            for c in (p, p.replace("/usr/bin/", "/bin/"), p.replace("/bin/", "/usr/bin/")):
                candidates.setdefault(c, set()).add(cmd)
    owners = {}
    if not candidates:
        return owners
    r = subprocess.run(["dpkg", "-S"] + sorted(candidates), capture_output=True, text=True)
    for line in r.stdout.splitlines():
        if ": " not in line:
            continue
        pkgs, path = line.split(": ", 1)
        for cmd in candidates.get(path.strip(), ()):
            owners.setdefault(cmd, set()).update(o.strip().split(":")[0] for o in pkgs.split(","))
    return owners


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
    table = read_table(os.path.join(root, "scripts", "commands.txt"))
    packages = read_packages(os.path.join(root, "scripts", "packages.txt"))
    problems, uses, probes = [], {}, {}
    for path, scan in scanned_files(root):
        rel = os.path.relpath(path, root)
        for no, cmd, probed in scan(path):
            (probes if probed else uses).setdefault(cmd, set()).add(rel)
            if cmd not in table:
                problems.append(f"{rel}:{no} calls '{cmd}', which scripts/commands.txt does not list")
    if "--list" in sys.argv:
        for cmd in sorted(set(uses) | set(probes)):
            print(cmd, table.get(cmd, ("?", "?")), sorted(uses.get(cmd, set()) | probes.get(cmd, set())))
    owners_here = owners_of(table)
    for cmd, (package, need) in sorted(table.items()):
        if need == "project":
            continue  # built by the project, or a Python module of setup's packages
        choices = package.split("|")  # packages that each provide it (Debian's, or another's)
        if need == "required" and not set(choices) & packages:
            essential = any(dpkg_field(p, "Essential") == "yes" or dpkg_field(p, "Priority") == "required"
                            for p in choices)
            if not essential:
                problems.append(f"'{cmd}' is required but its package {package} is not in scripts/packages.txt "
                                "and not part of every Debian system")
        owners = owners_here.get(cmd)
        if owners and not set(choices) & owners:
            problems.append(f"'{cmd}' comes from {', '.join(sorted(owners))} here, not {package} as "
                            "scripts/commands.txt says")
        for f in sorted(uses.get(cmd, set())):
            if need == "optional" and f not in probes.get(cmd, set()):
                problems.append(f"{f} calls optional '{cmd}' without `command -v {cmd}` first (it cannot skip)")
    for p in problems:
        print("external commands:", p)
    print(f"external commands: {len(set(uses) | set(probes))} commands in {len(list(scanned_files(root)))} files, "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
