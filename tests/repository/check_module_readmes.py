#!/usr/bin/env python3
"""Every source file of a module is listed in its README (issue 15 item 6: a map of the house).

A module is a folder with a CMakeLists.txt and a README.md. Each of its own .h, .cpp, .cpp.in
and .py files must be named in the README, either as itself or in brace form
(`Name.{h,cpp}`); a .cpp is covered by its listed header. Usage: check_module_readmes.py REPOSITORY_ROOT
"""
import os
import re
import sys

SOURCES = (".h", ".cpp", ".cpp.in", ".py")
SKIP = {"build", "build-sanitize", ".git"}
# Folders whose README.md is generated from data, not a map: experiments/bench's is the
# benchmark report (analysis/bench_report.py).
GENERATED = {os.path.join("experiments", "bench")}


def listed(readme, name):
    if name in readme:
        return True
    if name.endswith(".cpp") and name[:-4] + ".h" in readme:
        return True  # a header and its implementation hold one concept
    stem, _, ext = name.partition(".")
    return re.search(re.escape(stem) + r"\.\{[^}]*\b" + re.escape(ext) + r"\b[^}]*\}", readme) is not None


def main():
    root = sys.argv[1]
    missing, modules = [], 0
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIP and not d.startswith(".")]
        if "CMakeLists.txt" not in files or "README.md" not in files or folder == root:
            continue
        if os.path.relpath(folder, root) in GENERATED:
            continue
        modules += 1
        with open(os.path.join(folder, "README.md"), encoding="utf-8") as stream:
            readme = stream.read()
        for name in sorted(files):
            if name.endswith(SOURCES) and not listed(readme, name):
                missing.append(os.path.relpath(os.path.join(folder, name), root))
    if modules < 5:
        print(f"only {modules} modules found under {root}: wrong root?")
        return 1
    for path in missing:
        print(f"{path}: not listed in its folder's README.md")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
