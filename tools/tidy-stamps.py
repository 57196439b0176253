#!/usr/bin/env python3
"""Which sources clang-tidy must still look at.

A source is clean when clang-tidy found nothing in it and in the project headers it includes.
Its stamp is a hash over the clang-tidy version, .clang-tidy, the source and every project
header the dev build compiled it with (from `ninja -t deps`), so that editing a header makes
every source that includes it stale again. tools/clang-tidy.stamps (tracked, rewritten by
`./build.sh lint`, which checks everything) and build/clang-tidy.stamps (this checkout's own,
written after each clean partial run) hold the stamps of clean sources.

  tidy-stamps.py all                every source (core/, app/, editor/)
  tidy-stamps.py stale              the sources without a clean stamp
  tidy-stamps.py record FILE...     stamp these as clean in build/clang-tidy.stamps
  tidy-stamps.py record --all       stamp every source as clean in tools/clang-tidy.stamps
"""
import hashlib
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build", "dev")
TRACKED = os.path.join(ROOT, "tools", "clang-tidy.stamps")
LOCAL = os.path.join(ROOT, "build", "clang-tidy.stamps")
OURS = re.compile(r"^(core|app|editor)/.*\.cpp$")


def sources():
    with open(os.path.join(BUILD, "compile_commands.json")) as f:
        entries = json.load(f)
    out = {}
    for e in entries:
        path = os.path.relpath(os.path.join(e["directory"], e["file"]), ROOT)
        if OURS.match(path):
            words = e["command"].split()
            out[path] = os.path.normpath(os.path.join(e["directory"], words[words.index("-o") + 1]))
    return out


def deps():
    text = subprocess.run(["ninja", "-C", BUILD, "-t", "deps"], check=True, capture_output=True, text=True).stdout
    table, current = {}, None
    for line in text.splitlines():
        if line and not line.startswith(" "):
            current = os.path.normpath(os.path.join(BUILD, line.split(":")[0]))
            table[current] = []
        elif line.strip() and current:
            table[current].append(os.path.normpath(os.path.join(BUILD, line.strip())))
    return table


def stamp(source, headers, common):
    h = hashlib.sha256(common)
    for path in [os.path.join(ROOT, source)] + sorted(headers):
        h.update(os.path.relpath(path, ROOT).encode())  # the same in any checkout
        with open(path, "rb") as f:
            h.update(f.read())
    return h.hexdigest()


def stamps():
    version = subprocess.run(["clang-tidy", "--version"], check=True, capture_output=True).stdout
    with open(os.path.join(ROOT, ".clang-tidy"), "rb") as f:
        common = version + f.read()
    table = deps()
    out = {}
    build_dir = BUILD + os.sep
    for source, obj in sources().items():
        if obj not in table:
            raise SystemExit(f"tidy-stamps: {source} has not been compiled in build/dev yet")
        headers = [p for p in table[obj] if p.startswith(ROOT + os.sep) and not p.startswith(build_dir)
                   and os.path.relpath(p, ROOT) != source]
        out[source] = stamp(source, headers, common)
    return out


def read(path):
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {p: s for s, p in (line.split() for line in f if line.strip())}


def write(path, table):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path + ".tmp", "w") as f:
        for p in sorted(table):
            f.write(f"{table[p]} {p}\n")
    os.replace(path + ".tmp", path)


def main(argv):
    if argv[:1] == ["all"]:
        print("\n".join(sorted(sources())))
        return 0
    if argv[:1] == ["stale"]:
        now, clean, local = stamps(), read(TRACKED), read(LOCAL)
        for p, s in now.items():
            if clean.get(p) != s and local.get(p) == s:
                clean[p] = s
        for p in sorted(now):
            if clean.get(p) != now[p]:
                print(p)
        return 0
    if argv[:2] == ["record", "--all"]:
        write(TRACKED, stamps())
        return 0
    if argv[:1] == ["record"]:
        now, local = stamps(), read(LOCAL)
        for p in argv[1:]:
            source = os.path.relpath(os.path.abspath(p), ROOT)
            local[source] = now[source]
        write(LOCAL, local)
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
