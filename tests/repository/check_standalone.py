#!/usr/bin/env python3
"""Fails when a file of the repository reads, links or cites a path outside it.

btit must stand alone: a clone with nothing beside it builds, tests and documents itself
(docs/ holds the architecture and the specifications, tests/*/data the reference data). This
check lists every file git tracks or would track (`git ls-files`; without git, every file under the root except
build and results directories) and reports each line that mentions a path into the briefing
folder that sat beside the repository while btit was written. The patterns are assembled from
parts, so this file does not mention them itself (and other tools that grep for them stay quiet).

usage: check_standalone.py [ROOT]   (default: the repository containing this file)
"""
import os
import subprocess
import sys

_BRIEFING = "sha" + "red"
FORBIDDEN = ("../" + _BRIEFING, _BRIEFING + "/reference", _BRIEFING + "/DESIGN",
             _BRIEFING + "/seed", "/work/" + _BRIEFING)
SKIPPED_DIRS = {".git", "results", "__pycache__"}


def tracked_files(root):
    """Paths relative to root: git's tracked files, or a walk of the tree without git."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others",
                              "--exclude-standard"], check=True, capture_output=True).stdout
        files = [f for f in out.decode("utf-8", "replace").split("\0") if f]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for top, dirs, names in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS and not d.startswith("build")]
        files += [os.path.relpath(os.path.join(top, n), root) for n in names]
    return files


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), "..", ".."))
    files = tracked_files(root)
    hits = []
    for rel in files:
        if not os.path.isfile(os.path.join(root, rel)):
            continue  # a tracked file deleted from the work tree
        try:
            with open(os.path.join(root, rel), "rb") as f:
                data = f.read()
        except OSError as e:
            hits.append(f"{rel}: cannot read ({e})")
            continue
        for number, line in enumerate(data.decode("utf-8", "replace").splitlines(), 1):
            for pattern in FORBIDDEN:
                if pattern in line:
                    hits.append(f"{rel}:{number}: mentions '{pattern}': {line.strip()[:160]}")
    if hits:
        print("check_standalone: these lines point outside the repository "
              "(cite docs/ or commit the data under tests/):")
        print("\n".join(hits))
        return 1
    if len(files) < 100:  # a vacuous pass (wrong root, empty listing) must not look like success
        print(f"check_standalone: only {len(files)} files under {root}: wrong root?")
        return 1
    print(f"check_standalone: {len(files)} files checked, none points outside the repository")
    return 0


if __name__ == "__main__":
    sys.exit(main())
