#!/usr/bin/env bash
# Fails when a tracked file refers to a path outside the repository. A user's
# clone has only the repository, so everything the project needs (data
# included) must be inside it. Flags:
#   - relative paths ("../x", "../../x") that, resolved from the file's own
#     folder or from the repository root, climb out of the repository;
#   - the names of folders that live beside a clone on a developer's machine
#     (a sibling "shared" data folder) and absolute paths under /work or /home.
# Usage: bash scripts/check-self-contained.sh   (exit 0 clean, 1 with the lines)
set -euo pipefail
cd "$(dirname "$0")/.."

if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "check-self-contained: not a git checkout; nothing to check" >&2
  exit 0
fi

git ls-files -z | python3 -c '
import os, re, sys
files = [f for f in sys.stdin.buffer.read().decode().split("\0") if f]
self_name = "scripts/check-self-contained.sh"
relative = re.compile(r"(?<![\w.])((?:\.\./)+)[\w.-]")
named = re.compile(r"shared[/]data|(?<![\w.])/work/|(?<![\w.])/home/[a-z]")
bad = []
for f in files:
    if f == self_name or not os.path.isfile(f):
        continue
    with open(f, "rb") as fh:
        data = fh.read()
    if b"\0" in data[:8192]:
        continue  # binary (NetCDF data)
    text = data.decode("utf-8", "replace")
    depth = f.count("/")  # folders between the repository root and the file
    for n, line in enumerate(text.splitlines(), 1):
        if named.search(line):
            bad.append(f"{f}:{n}: {line.strip()}")
            continue
        for m in relative.finditer(line):
            ups = m.group(1).count("../")
            # Outside the repository whether it is read from the file folder or the root.
            if ups > depth:
                bad.append(f"{f}:{n}: {line.strip()}")
                break
if bad:
    print("check-self-contained: tracked files refer to paths outside the repository:", file=sys.stderr)
    for b in bad:
        print("  " + b, file=sys.stderr)
    sys.exit(1)
print(f"check-self-contained: {len(files)} tracked files, none refers to a path outside the repository")
'
