#!/usr/bin/env python3
"""The benchmark tables of the docs, regenerated from the commands that make them.

Every table of timings or memory in the docs sits in a block

    <!-- table NAME: COMMAND -->
    (what COMMAND printed on its standard output)
    <!-- end table NAME -->

  scripts/doc_table.py run DOC NAME   runs COMMAND from the repository root
                                      (bash -c) and replaces the block's
                                      content with its standard output; a
                                      command that fails leaves DOC alone
  scripts/doc_table.py list [DOC...]  lists the blocks (default: every doc)

The commands print their tables with the load average of their run.
tests/doc_tables.rs checks that every such table is in a block, that the
block's command names a script or benchmark of the repository, and that the
block states the load average.
"""
import glob
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
BEGIN = re.compile(r"^<!-- table ([A-Za-z0-9_.-]+): (.+) -->$")
END = "<!-- end table {} -->"


def docs():
    files = ["README.md", "lcp/README.md", "lcp-py/README.md"]
    files += sorted(os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "docs", "*.md")))
    return [f for f in files if os.path.exists(os.path.join(ROOT, f))]


def blocks(text):
    """(name, command, first content line, end line) of each block."""
    lines = text.split("\n")
    out = []
    for i, line in enumerate(lines):
        m = BEGIN.match(line)
        if m:
            name, command = m.group(1), m.group(2)
            end = lines.index(END.format(name), i + 1)
            out.append((name, command, i + 1, end))
    return out


def run(doc, name):
    path = os.path.join(ROOT, doc)
    text = open(path).read()
    found = [b for b in blocks(text) if b[0] == name]
    if not found:
        sys.exit(f"{doc}: no block <!-- table {name}: ... -->")
    _, command, first, end = found[0]
    print(f"{doc}, table {name}: {command}", file=sys.stderr)
    result = subprocess.run(["bash", "-c", command], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    if result.returncode != 0:
        sys.exit(f"{doc}, table {name}: the command failed (exit {result.returncode}); {doc} unchanged")
    # Read again: the page may have been edited while the command ran.
    text = open(path).read()
    found = [b for b in blocks(text) if b[0] == name]
    if not found:
        sys.exit(f"{doc}: the block {name} went away while its command ran")
    _, _, first, end = found[0]
    lines = text.split("\n")
    body = result.stdout.strip("\n").split("\n")
    open(path, "w").write("\n".join(lines[:first] + body + lines[end:]))
    print(f"{doc}: table {name} replaced ({len(body)} lines)", file=sys.stderr)


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "list":
        for doc in sys.argv[2:] or docs():
            for name, command, _, _ in blocks(open(os.path.join(ROOT, doc)).read()):
                print(f"{doc}\t{name}\t{command}")
    elif len(sys.argv) == 4 and sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
